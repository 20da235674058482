# INS/GNSS+FI -> P2D-NDT -> FDE -> DynamicMap (paper Fig. 10): as ins_gnss_fi_ndt_fde.yaml,
# plus the RTS smoother of the INS/GNSS+FI filter (the offline mapping solution) and the dynamic
# map: the local sliding-window OctoMap follows the FDE's choice (scans without an accepted pose
# are not inserted); the drive map is built from the RTS solution at the end of data and written
# to DIR/maps/<DIR name>.bt, .ot, .pcd and _top.png.
#   ins_ndt_fdie run --pipeline launch_cfg/pipelines/ins_gnss_fi_ndt_fde_map.yaml --scenario S.yaml --out DIR
name: ins_gnss_fi_ndt_fde_map
datum: {source: first_fix}
solutions: {primary: ndt_fde, baseline: ins_gnss_fi}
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
      rts_solution_name: rts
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
  - module: libins_ndt_fdie_fdie_arbitrator.so
    class_name: ins_ndt_fdie::FdieArbitrator
    name: fdie
    params:
      file: ../params/fdie_arbitrator.yaml
      solution_name: ndt_fde
      nav_state_source: ins_gnss_fi
      scan_match_source: ndt
  - module: libins_ndt_fdie_dynamic_map.so
    class_name: ins_ndt_fdie::DynamicMap
    name: map
    observes: [sensors, fdie, ins_gnss_fi]
    params:
      file: ../params/dynamic_map.yaml
      solution: ndt_fde
      drive_map: {solution: rts}
