# Test fixture: the shipped primary pipeline (launch_cfg/pipelines/ins_gnss_lidar.yaml) with
# one change, the NDT window starts at the first scan. On the 13 s smoke drive the filter's
# attitude never gets below the NDT's start limit (0.3 deg), so with the shipped file no scan is
# registered and nothing is fed back: the aided filter equals the unaided one and the cycle
# filter -> NDT -> FDE -> filter is not exercised. With this file it is (the aided and unaided
# filters differ by 0.2 m). Keep the rest equal to the shipped file.
name: ins_gnss_lidar_ndt_from_start
datum: {source: first_fix}
solutions: {primary: ins_gnss_lidar, baseline: ins_gnss_fi}
inputs:
  topics: {imu: /imu/data, gnss_fix: /gnss/fix, gnss_velocity: /gnss/vel, wheel_speed: /vehicle/speed,
           lidar: /velodyne_points}
  required: [imu, gnss_fix, lidar]
  reorder_window_s: 0.5
plugins:
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: ins_gnss_lidar
    observes: [sensors, fdie]
    params:
      file: ../../launch_cfg/params/ins_gnss_filter.yaml
      solution_name: ins_gnss_lidar
      write_decisions_csv: true
      lidar_motion_source: fdie
      filter:                       # as ins_gnss_fi_tactical.yaml (urban GNSS, tactical IMU)
        imu_grade: tactical
        gnss_noise_scale_adaptive: true
        # gnss_noise_scale_learn_from: gate_passed with lockout_readmission: inflate_noise is
        # more accurate on clean drives but locks onto a wrong position after a long GNSS
        # outage or a start at an NLOS spot (bench/results/aided_ekf_urban_loop.md): not the
        # default while the filter's covariance is overconfident.
        gnss_position_test: horizontal_vertical
        imu_mounting_sigma_deg: 3
        lockout_readmission: by_cause
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: ins_gnss_fi
    observes: [sensors]
    params:
      file: ../../launch_cfg/params/ins_gnss_filter.yaml
      solution_name: ins_gnss_fi
      rts_solution_name: rts
      filter:                       # the same filter, not aided
        imu_grade: tactical
        gnss_noise_scale_adaptive: true
        gnss_position_test: horizontal_vertical
        imu_mounting_sigma_deg: 3
        lockout_readmission: by_cause
  - module: libins_ndt_fdie_ndt_matcher.so
    class_name: ins_ndt_fdie::NdtMatcher
    name: ndt
    observes: [sensors, ins_gnss_lidar]
    params:
      file: ../../launch_cfg/params/ndt_matcher.yaml
      solution_name: ndt
      prior: nav_state
      prior_source: ins_gnss_lidar
      start_max_prior_std_m: 0.0           # no limit: the window starts at the first scan
      start_max_prior_attitude_std_deg: 0.0
  - module: libins_ndt_fdie_fdie_arbitrator.so
    class_name: ins_ndt_fdie::FdieArbitrator
    name: fdie
    observes: [ins_gnss_lidar, ndt]
    params:
      file: ../../launch_cfg/params/fdie_arbitrator.yaml
      solution_name: ndt_fde
      nav_state_source: ins_gnss_lidar
      scan_match_source: ndt
      fde:
        ndt_position_std_floor_m: 0.5
        ndt_attitude_std_floor_deg: 1.0
  - module: libins_ndt_fdie_integrity_monitor.so
    class_name: ins_ndt_fdie::IntegrityMonitor
    name: integrity
    observes: [ins_gnss_lidar, ins_gnss_fi, fdie]
    params:
      file: ../../launch_cfg/params/integrity_monitor.yaml  # integrity_ins_gnss_lidar.csv: PLs, alerts, events
