# viz component (components/viz): Foxglove 3D-panel topics rt/viz/scene, rt/viz/map_cloud,
# rt/viz/pose, rt/viz/tf. Not in any system file by default; add
#   - {name: viz, plugin: viz, params: ../viz.yaml}
# to a system's components to get them (and record them with `hyfcq record --all`).
# Rates are in the executor's time (simulated time under lockstep).
world_frame: world          # fixed frame id of every message
body_frame: base_link       # child frame of rt/viz/tf
use_sim_truth: false        # true: robot pose from sim_status ground truth, not odometry
scene_rate_hz: 2.0          # SceneUpdate of the robot [Hz]; trajectory + obstacles on change
scene_refresh_s: 5.0        # trajectory + obstacles sent again at least this often [s]
cloud_rate_hz: 0.5          # map PointCloud, at most this often, once per map version [Hz]
pose_rate_hz: 10.0          # PoseInFrame + FrameTransform [Hz]
trajectory_samples: 200     # points of the trajectory line strip
max_obstacle_cubes: 3000    # obstacle boxes (merged voxels) in the scene, largest kept beyond; 0 = none
max_cloud_points: 200000    # points of the map cloud (subsampled beyond)
robot_size_m: [0.4, 0.4, 0.15]  # robot cube x, y, z [m]
