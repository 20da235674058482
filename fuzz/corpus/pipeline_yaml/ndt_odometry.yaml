# LiDAR-only NDT odometry: each scan registered to the sliding window of the last 5 scans,
# with a constant-velocity prior (no INS/GNSS). The map frame starts at the first scan.
#   ins_ndt_fdie run --pipeline launch_cfg/pipelines/ndt_odometry.yaml --bag B.bag --out DIR
name: ndt_odometry
solutions: {primary: ndt_odometry}
inputs:
  topics: {lidar: /velodyne_points}
  required: [lidar]
  reorder_window_s: 0.5
plugins:
  - module: libins_ndt_fdie_ndt_matcher.so
    class_name: ins_ndt_fdie::NdtMatcher
    name: ndt_odometry
    params:
      file: ../params/ndt_matcher.yaml
      solution_name: ndt_odometry
      prior: constant_velocity
