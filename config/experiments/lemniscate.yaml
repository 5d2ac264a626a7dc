# Ground tracking experiment of the paper (Sect. VI, Table II): lemniscate of Gerono, 3.6 m x 1.4 m, v_max 1.0 m/s.
# vehicle_sim (open floor, seeded noise) + actuator_bridge + ground_tracker, driven by
# reference_player; tracking_recorder judges the ground truth against the reference and ends
# the run. `hyfcq experiment lemniscate` runs this file over seeds (vehicle_sim seed = run index);
# one run: tools/netns-run build/bin/hyfcq run config/experiments/lemniscate.yaml
# reference_player and tracking_recorder must be given the same curve parameters.
name: hyfcq_experiment_lemniscate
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
    params: {shape: lemniscate, length_m: 3.6, width_m: 1.4, v_max_mps: 1.0, ramp_s: 2.0, laps: 1.0, start_time_s: 3.0, lead_in_m: 1.0,
                    scenario_file: config/scenarios/open_floor.yaml}
  - name: tracking_recorder
    plugin: tracking_recorder
    params: {shape: lemniscate, length_m: 3.6, width_m: 1.4, v_max_mps: 1.0, ramp_s: 2.0, laps: 1.0, start_time_s: 3.0, lead_in_m: 1.0,
                    scenario_file: config/scenarios/open_floor.yaml,
             out_file: out/experiment_lemniscate_metrics.json, csv_file: out/experiment_lemniscate.csv, settle_s: 1.0}
