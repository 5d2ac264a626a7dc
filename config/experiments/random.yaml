# Ground tracking of a held-out random smooth curve (seeded, |curvature| <= 1 1/m), 8 m, 0.8 m/s.
# vehicle_sim (open floor, seeded noise) + actuator_bridge + ground_tracker, driven by
# reference_player; tracking_recorder judges the ground truth against the reference and ends
# the run. `hyfcq experiment suite` runs such curves (other seeds) over vehicle seeds (vehicle_sim seed = run index);
# one run: tools/netns-run build/bin/hyfcq run config/experiments/random.yaml
# reference_player and tracking_recorder must be given the same curve parameters.
name: hyfcq_experiment_random
executor: lockstep
rate: 0
duration_s: 120          # hard stop; the recorder ends the run after the reference
components:
  - name: vehicle_sim
    plugin: vehicle_sim
    params: ../vehicle_sim.yaml
    set: {scenario_file: config/scenarios/open_floor.yaml, seed: 1}
  - name: actuator_bridge
    plugin: actuator_bridge
    params: ../actuator_bridge.yaml
  - name: ground_tracker
    plugin: ground_tracker
    params: ../ground_tracker.yaml
  - name: reference_player
    plugin: reference_player
    params: {shape: random, seed: 1, length_m: 8.0, max_curvature_1pm: 1.0, v_max_mps: 0.8, ramp_s: 2.0, laps: 1.0, start_time_s: 3.0, lead_in_m: 1.0,
                    scenario_file: config/scenarios/open_floor.yaml}
  - name: tracking_recorder
    plugin: tracking_recorder
    params: {shape: random, seed: 1, length_m: 8.0, max_curvature_1pm: 1.0, v_max_mps: 0.8, ramp_s: 2.0, laps: 1.0, start_time_s: 3.0, lead_in_m: 1.0,
                    scenario_file: config/scenarios/open_floor.yaml,
             out_file: out/experiment_random_metrics.json, csv_file: out/experiment_random.csv, settle_s: 1.0}
