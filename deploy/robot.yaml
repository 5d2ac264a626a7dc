# The real robot (no vehicle_sim): PX4 v1.14 through the uXRCE-DDS agent, the PCA9685 morph
# servo on i2c, the mapper from a pre-built map and/or the depth camera's points, the rest of
# the stack. Installed as /opt/hyfcq/deploy/robot.yaml and started by
#   systemctl enable --now microxrce-agent hyfcq-launch@robot
# (deploy/systemd). By hand, from the repository root: build/bin/hyfcq launch deploy/robot.yaml
# Before the first run: README "Bring-up on the real robot" (PX4 parameters, hyfcq-px4_check).
#
# Inputs this file expects from the robot's own drivers (not part of hyfcq):
#   vio_odometry   the VIO (world ENU / body FLU), forwarded to PX4's external vision input
#                  fmu/in/vehicle_visual_odometry, so EKF2 fuses it (EKF2_EV_CTRL);
#   depth_points   world-frame depth points + sensor pose (mapper live_clouds).
# The stack's own odometry is PX4's EKF2 output (fmu/out/vehicle_odometry, via the bridge).
stop_timeout_s: 5
processes:
  - {name: actuator_bridge, component: actuator_bridge, params: ../config/actuator_bridge.yaml,
     args: [--set, auto_arm=false,             # the pilot switches to OFFBOARD and arms
            --set, servo_backend=pca9685,      # DS3230 on the PCA9685
            --set, i2c_device=/dev/i2c-1, --set, pca9685_address=64,
            --set, forward_visual_odometry=true],  # PX4 started with -n NS: add px4_namespace=NS
     restart: on-failure, max_restarts: 3, restart_backoff_s: 1.0}
  - {name: mapper, component: mapper, params: ../config/mapper.yaml,
     args: [--set, 'scenario_file=""',         # no simulated scene on the robot
            --set, map_file=maps/site.pcd],    # pre-built map (.pcd / .bt); '""' = depth only
     restart: on-failure, max_restarts: 3, restart_backoff_s: 2.0}
  - {name: hybrid_planner, component: hybrid_planner, params: ../config/hybrid_planner.yaml,
     restart: on-failure, max_restarts: 3, restart_backoff_s: 2.0}
  - {name: ground_tracker, component: ground_tracker, params: ../config/ground_tracker.yaml,
     restart: on-failure, max_restarts: 3, restart_backoff_s: 2.0}
  - {name: aerial_tracker, component: aerial_tracker, params: ../config/aerial_tracker.yaml,
     restart: on-failure, max_restarts: 3, restart_backoff_s: 2.0}
  - {name: mode_manager, component: mode_manager, params: ../config/mode_manager.yaml,
     restart: on-failure, max_restarts: 3, restart_backoff_s: 2.0}
  - {name: mission_monitor, component: mission_monitor, params: robot_monitor.yaml}
