# The CI fault campaign (issue 8): the scenarios that run in CI, as data. Each one is a composed
# lockstep run of config/systems/sim.yaml (paper scene 1, seeded, ~1-4 s of wall time) with the
# faults below, and is implemented by the named test of tests/faults/fault_test.cpp
# (`ctest -R fault_test`). Fault keys are those of a system file's `faults:` list
# (runtime/include/hyfcq/runtime/fault.hpp); `actions` are timed actions of the test's saboteur
# component (a freeze of a component's callbacks, or publishing an input).
#
# Process faults (SIGKILL / SIGSTOP of a process of a multi-process deployment) are in
# config/faults/process_ci.yaml (`hyfcq faults run`, tests/faults/process_fault_test.cpp).
#
# Every scenario is judged on vehicle_sim's ground truth (sim_status): no collision, every PX4
# rates setpoint that reaches vehicle_sim finite with |thrust| <= 1, plus the `expect` entries.
name: ci
system: ../systems/sim.yaml
scenarios:
  - name: odom_drop30_delay50
    test: Faults.OdometryDropAndDelayMissionCompletesWithBoundedError
    faults:
      - {topic: odometry, component: mode_manager, drop: 0.3, delay_ms: 50, jitter_ms: 20, seed: 1}
      - {topic: odometry, component: ground_tracker, drop: 0.3, delay_ms: 50, jitter_ms: 20, seed: 2}
      - {topic: odometry, component: aerial_tracker, drop: 0.3, delay_ms: 50, jitter_ms: 20, seed: 3}
    expect: {final_state: GOAL_REACHED, collisions: 0, e_ap_max_ratio_to_clean: 2.0}
    baseline: clean            # the same system without faults, run in the same test

  # Odometry with valid floats but impossible content, interleaved with the real stream at 10 Hz,
  # while crawling (6-8 s) and flying (20-22 s): every receiver's OdometryGate refuses each one.
  - name: odom_finite_garbage
    test: Faults.CorruptedButFiniteOdometryIsRejectedAndCountedAndTheMissionCompletes
    duration_s: 90
    actions:
      - {at_s: [6.0, 20.0], every_s: 0.1, count: 20, publish: odometry,
         value: "latest real sample, stamp + 1 ms, cycling: x + 40 m, x + 1.5 m, v_y 50 m/s, |q| 0.8"}
    expect: {states_at: {7.0: CRAWL_TRACKING, 21.0: FLY_TRACKING}, mission_status_rejected_inputs_min: 40,
             trackers: {odometry_rejected_jump: 20, odometry_rejected_too_fast: 10,
                        rejected_non_finite_min: 10, odometry_reanchored: 0},
             final_state: GOAL_REACHED, collisions: 0}

  - name: odom_drop100
    test: Faults.OdometryTotalDropRefusesTheGoalAndTheVehicleStaysPut
    duration_s: 8
    faults:
      - {topic: odometry, component: mode_manager, drop: 1.0, seed: 1}
      - {topic: odometry, component: ground_tracker, drop: 1.0, seed: 1}
      - {topic: odometry, component: aerial_tracker, drop: 1.0, seed: 1}
    expect: {reason_contains: "no fresh odometry", states: [IDLE, HOLD], max_displacement_m: 0.05}

  # Odometry stops mid-mission. Fault hooks have no time window, so the only odometry source
  # (actuator_bridge) is frozen instead; that also stops the commands to vehicle_sim.
  - name: odom_lost_crawl
    test: Faults.OdometryLostWhileCrawlingHoldsThenRecovers
    duration_s: 90
    actions:
      - {at_s: 7.0, freeze: actuator_bridge}
      - {at_s: 9.0, unfreeze: actuator_bridge}
    expect: {state_before: CRAWL_TRACKING, hold_within_s: 0.6,
             hold_reason_any_of: ["odometry stale", "tracking error"], speed_at_unfreeze_max_mps: 0.05,
             final_state: GOAL_REACHED}

  - name: odom_lost_fly
    test: Faults.OdometryLostWhileFlyingHoldsThenRecovers
    duration_s: 90
    actions:
      - {at_s: 21.0, freeze: actuator_bridge}
      - {at_s: 22.0, unfreeze: actuator_bridge}
    expect: {state_before: FLY_TRACKING, hold_within_s: 0.6,
             hold_reason_any_of: ["odometry stale", "tracking error"],
             hovering_3s_after_unfreeze: {speed_max_mps: 0.2, z_min_m: 0.5, armed: true},
             final_state: GOAL_REACHED}

  - name: corrupt20
    test: Faults.CorruptedPayloadsOnEveryTopicNothingCrashesAndTheVehicleStaysSafe
    duration_s: 120
    # every topic every stack component receives (vehicle_sim = the world and mission_monitor =
    # the judge are not faulted); test_fault_probe counts corrupted/rejected samples
    faults:
      - {topic: "*", component: actuator_bridge, corrupt: 0.2, seed: 11}
      - {topic: "*", component: mapper, corrupt: 0.2, seed: 12}
      - {topic: "*", component: hybrid_planner, corrupt: 0.2, seed: 13}
      - {topic: "*", component: mode_manager, corrupt: 0.2, seed: 14}
      - {topic: "*", component: ground_tracker, corrupt: 0.2, seed: 15}
      - {topic: "*", component: aerial_tracker, corrupt: 0.2, seed: 16}
      - {topic: "*", component: test_fault_probe, corrupt: 0.2, seed: 17}
    expect: {no_crash: true, final_state_any_of: [GOAL_REACHED, HOLD, GOAL_FAILED], hold_at_rest_max_mps: 0.2,
             mission_status_rejected_inputs_min: 1}

  - name: bad_inputs
    test: Faults.BadInputsAreRefusedWithAReasonAndNothingUnsafeReachesTheVehicle
    duration_s: 90
    actions:
      - {at_s: 1.0, publish: goal, value: {goal_id: 101, position_m: [.nan, 0, 0]}, reason: goal}
      - {at_s: 1.4, publish: goal, value: {goal_id: 102, position_m: [1, .inf, 0]}, reason: goal}
      - {at_s: 1.8, publish: goal, value: {goal_id: 103, position_m: [20, 0, 0]},
         reason: "outside the map bounds"}
      - {at_s: 6.0, publish: trajectory, value: "8 control points, one NaN", reason: refused}
      - {at_s: 6.4, publish: trajectory, value: "2 control points", reason: refused}
      - {at_s: 6.8, publish: trajectory, value: "start 100 s in the past", reason: "in the past"}
      - {at_s: 7.2, publish: trajectory, value: "start 100 s in the future", reason: "in the future"}
      - {at_s: 8.0, repeat: 5, period_s: 0.02, publish: ground_command, value: {source: 1, throttle: .nan}}
      - {at_s: 8.005, repeat: 5, period_s: 0.02, publish: ground_command,
         value: {source: 1, throttle: 5.0, body_rates_radps: [50, 50, 50]}}
      - {at_s: 8.01, repeat: 5, period_s: 0.02, publish: aerial_command,
         value: {source: 2, throttle: 0.5, body_rates_radps: [.nan, .nan, .nan]}}
    expect: {each_counted_in: mission_status.rejected_inputs, state_before_goal: IDLE,
             state_6_to_9_s: CRAWL_TRACKING, max_displacement_before_goal_m: 0.02,
             bridge: {rejected_non_finite_min: 5, rejected_out_of_range_min: 5,
                      rejected_inactive_source_min: 5},
             final_state: GOAL_REACHED}

  - name: goal_in_wall
    test: Faults.GoalInsideTheWallIsRefusedAtTheBoundary
    duration_s: 5
    goal_sequencer: false
    actions:
      - {at_s: 1.0, publish: goal, value: {goal_id: 104, position_m: [6.15, 0, 0.5]}}
    expect: {reason_contains: "inside an obstacle", states: [IDLE], max_displacement_m: 0.02}
