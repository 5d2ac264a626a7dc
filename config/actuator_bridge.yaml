# Parameters of actuator_bridge for SIMULATION (vehicle_sim). `hyfcq component describe
# actuator_bridge` lists every key with its range and unit; unknown keys are an error.
# deploy/robot.yaml overrides auto_arm: false and servo_backend: pca9685 on the robot.

# Offboard handshake (PX4: stream > 2 Hz for ~1 s, then DO_SET_MODE OFFBOARD + ARM)
auto_arm: true                    # sim: we switch and arm; robot: false (the pilot does)
offboard_rate_hz: 20              # OffboardControlMode stream [Hz]; COM_OF_LOSS_T 0.5 s = 10 periods
offboard_setpoints_before_request: 22  # ~1.1 s of stream before the request (PX4: ~1 s)
offboard_retry_interval_s: 1.0    # re-send unconfirmed mode / arm
offboard_max_attempts: 5          # then give up (0 = never)
px4_target_system: 1
px4_target_component: 1
source_system: 1
source_component: 1
px4_status_timeout_s: 2.0         # autopilot_state.connected false after this (PX4 v1.14:
                                  # vehicle_status 2 Hz + on change; 2 s = 3 lost samples)
sequencer_status_timeout_s: 2.0   # handshake restarts after a status loss this long
px4_namespace: ""                 # PX4 started with -n NS: "NS" -> rt/NS/fmu/...
max_vehicle_commands_per_s: 4     # vehicle_commands in any 1 s (campaign limit 5)
forward_visual_odometry: false    # robot: true (vio_odometry -> fmu/in/vehicle_visual_odometry)

# Command gate and watchdog
control_rate_hz: 100              # watchdog step / rates-setpoint rate (also sent per command)
command_timeout_s: 0.1            # stale command: ground -> zero, air -> PX4 hold
crawl_throttle_max: 0.2           # paper: crawl throttle capped at 0.2
flight_throttle_max: 1.0
max_body_rate_radps: 12.0         # larger |rate| is rejected (out of range)
max_command_lead_s: 0.05          # command stamps further in the future are rejected
hold_retry_interval_s: 0.3        # repeat the hold request while PX4 is still in OFFBOARD
hold_fallback_timeout_s: 0.6      # still OFFBOARD after this (Hold refused): AUTO_LAND
land_retry_interval_s: 0.5        # repeat AUTO_LAND while PX4 is still in OFFBOARD
reengage_settle_s: 1.0            # after an in-air hold: stream fresh this long, then re-engage
reengage_min_interval_s: 5.0      # at most one in-air re-engage per this

# Airborne detection (PX4 v1.14: no vehicle_land_detected over DDS, takeoff_time kept until
# disarm): odometry height above the ground reference, vertical speed, forwarded throttle
# The heights must cover the VIO's height drift over a flight (a real VIO drifts a few cm in
# z; vehicle_sim's nominal profile 0.002-0.005 m/sqrt(s), ~3 cm after 30 s): with 0.06 m a
# landed robot was still "airborne" for the bridge, which refused the morph to CRAWL
# (`hyfcq experiment wall --profile nominal`: 9 of 20 runs held after landing).
airborne_takeoff_height_m: 0.20
airborne_landed_height_m: 0.10
airborne_landed_speed_mps: 0.15
airborne_landed_throttle: 0.25
airborne_landed_time_s: 0.5

# Status
status_rate_hz: 10                # bridge_status (and morph_state while it changes)

# Morph servo
servo_backend: sim                # sim: servo_command to vehicle_sim; pca9685: i2c servo
initial_morph: crawl              # assumed until the first command / sim report
morph_travel_time_s: 1.5          # travel-time estimate for morph_state progress
sim_status_timeout_s: 0.5         # sim backend: morph state from sim_status while fresh
servo_channel: 0
servo_crawl_angle_rad: 0.0
servo_fly_angle_rad: 1.5707963267948966
servo_min_pulse_us: 500           # DS3230: 500-2500 us over 0-270 deg
servo_max_pulse_us: 2500
servo_min_angle_rad: 0.0
servo_max_angle_rad: 4.71238898038469
i2c_device: /dev/i2c-1            # pca9685 backend only
pca9685_address: 64               # 0x40
pca9685_pwm_hz: 50
pca9685_oscillator_hz: 25000000
