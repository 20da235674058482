# INS/GNSS+FI as the prior of P2D-NDT against the 5-scan sliding window (paper Table 5):
# trajectory.csv is the NDT solution, trajectory_ins_gnss_fi.csv its prior; ndt_scans_ndt.csv
# has every registration's fields (pure/IDM choice and why, score, iterations, timing).
# Extrinsics come from the data's /tf_static (base_link <- velodyne, base_link <- gnss_link),
# else from the params' lever arms and boresight.
#   ins_ndt_fdie run --pipeline launch_cfg/pipelines/ins_gnss_fi_ndt.yaml --scenario S.yaml --out DIR
name: ins_gnss_fi_ndt
datum: {source: first_fix}
solutions: {primary: ndt, baseline: ins_gnss_fi}
inputs:
  topics: {imu: /imu/data, gnss_fix: /gnss/fix, gnss_velocity: /gnss/vel, wheel_speed: /vehicle/speed,
           lidar: /velodyne_points}
  required: [imu, gnss_fix, lidar]
  reorder_window_s: 0.5
plugins:
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: ins_gnss_fi
    params:
      file: ../params/ins_gnss_filter.yaml
      solution_name: ins_gnss_fi
      filter:                       # as ins_gnss_fi_tactical.yaml (urban GNSS, tactical IMU)
        imu_saturation_min_duration_s: 0.2   # a flat top this long is a saturated axis
        imu_grade: tactical
        gnss_noise_scale_adaptive: true
        gnss_position_test: horizontal_vertical
        imu_mounting_sigma_deg: 3
        lockout_readmission: by_cause
  - module: libins_ndt_fdie_ndt_matcher.so
    class_name: ins_ndt_fdie::NdtMatcher
    name: ndt
    params:
      file: ../params/ndt_matcher.yaml
      solution_name: ndt
      prior: nav_state
      prior_source: ins_gnss_fi
