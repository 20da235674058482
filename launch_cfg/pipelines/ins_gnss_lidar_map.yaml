# The LiDAR-aided pipeline (ins_gnss_lidar.yaml) with the dynamic map: the local sliding-window
# OctoMap follows the aided solution (the primary); the drive map (paper Fig. 10) is built from
# the RTS smoother of the INS/GNSS+FI filter at the end of data and written to
# DIR/maps/<DIR name>.bt, .ot, .pcd and _top.png. Scans without an accepted pose are not inserted.
#   ins_ndt_fdie run --pipeline launch_cfg/pipelines/ins_gnss_lidar_map.yaml --scenario S.yaml --out DIR
name: ins_gnss_lidar_map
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
      file: ../params/ins_gnss_filter.yaml
      solution_name: ins_gnss_lidar
      write_decisions_csv: true
      lidar_motion_source: fdie
      filter:                       # as ins_gnss_lidar.yaml (a test keeps them equal)
        imu_saturation_min_duration_s: 0.2   # a flat top this long is a saturated axis
        imu_grade: tactical
        gnss_noise_scale_adaptive: true
        # The GNSS noise scale learns only from fixes that pass the chi² test: a run of NLOS
        # fixes cannot inflate R until it admits itself, since the LiDAR-held prediction
        # is the better judge.
        gnss_noise_scale_learn_from: gate_passed
        # The LiDAR motions' covariance scaled to their innovations (the registration's
        # Laplace covariance is several times too small): the filter keeps them instead of
        # rejecting half of them.
        lidar_motion_noise_scale_adaptive: true
        gnss_position_test: horizontal_vertical
        imu_mounting_sigma_deg: 3
        lockout_readmission: by_cause
        # The LiDAR-aided prediction holds for longer than an NLOS street lasts: give way to
        # GNSS only after 30 s of disagreement (3 s re-admitted the NLOS fixes that follow
        # an outage in a canyon: bench/results/aided_ekf_rules_urban_loop.md).
        lockout_min_duration_s: 30
        # The GNSS multipath that changes over tens of seconds as a Gauss-Markov error state,
        # not white noise: with the LiDAR holding the relative motion, fusing it as white
        # made the position covariance 10x too small in variance (horizontal NEES 32 for 2
        # dof) and the filter followed the slow error. A quarter of each fix's reported
        # variance, correlation time 20 s: the receiver model of the simulator's GNSS (reported
        # 0.4 / 0.8 m, of which 0.2 / 0.4 m Gauss-Markov over 20 s; see
        # bench/results/aided_ekf_gnss_correlated_error.md).
        gnss_correlated_error_fraction: 0.25
        gnss_correlated_error_time_constant_s: 20
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: ins_gnss_fi
    observes: [sensors]
    params:
      file: ../params/ins_gnss_filter.yaml
      solution_name: ins_gnss_fi
      rts_solution_name: rts
      filter:                       # the same filter, not aided
        imu_saturation_min_duration_s: 0.2   # a flat top this long is a saturated axis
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
      file: ../params/ndt_matcher.yaml
      solution_name: ndt
      prior: nav_state
      prior_source: ins_gnss_lidar
  - module: libins_ndt_fdie_fdie_arbitrator.so
    class_name: ins_ndt_fdie::FdieArbitrator
    name: fdie
    observes: [ins_gnss_lidar, ndt]
    params:
      file: ../params/fdie_arbitrator.yaml
      solution_name: ndt_fde
      nav_state_source: ins_gnss_lidar
      scan_match_source: ndt
      fde:
        ndt_position_std_floor_m: 0.5
        ndt_attitude_std_floor_deg: 1.0
  - module: libins_ndt_fdie_dynamic_map.so
    class_name: ins_ndt_fdie::DynamicMap
    name: map
    observes: [sensors, ins_gnss_lidar, ins_gnss_fi]
    params:
      file: ../params/dynamic_map.yaml
      drive_map: {solution: rts}
