# Every row of the paper's Tables 4-6 in one run of one drive (what scripts/demo and
# `ins_ndt_fdie bench fdie` use by default): INS/GNSS (no fault isolation), INS/GNSS+FI,
# +NDT (Table 5), +NDT+FDE (FDE only), +NDT with the mapping FDI in its window, and
# +NDT+FDI+FDE (Table 6), and beyond the paper the LiDAR-aided EKF (ins_gnss_lidar). The first
# two matchers and arbitrators follow the INS/GNSS+FI prior, the third the aided filter.
#   ins_ndt_fdie run --pipeline launch_cfg/pipelines/paper_tables.yaml --scenario S.yaml --out DIR
name: paper_tables
datum: {source: first_fix}
solutions: {primary: ndt_fdie, baseline: ins_gnss_fi}
inputs:
  topics: {imu: /imu/data, gnss_fix: /gnss/fix, gnss_velocity: /gnss/vel, wheel_speed: /vehicle/speed,
           lidar: /velodyne_points}
  required: [imu, gnss_fix, lidar]
  reorder_window_s: 0.5
plugins:
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: ins_gnss
    params:
      file: ../params/ins_gnss_filter.yaml
      solution_name: ins_gnss
      filter:                       # as ins_gnss_fi_tactical.yaml (urban GNSS, tactical IMU)
        imu_saturation_min_duration_s: 0.2   # a flat top this long is a saturated axis
        imu_grade: tactical
        gnss_noise_scale_adaptive: true
        gnss_position_test: horizontal_vertical
        imu_mounting_sigma_deg: 3
        lockout_readmission: by_cause
        fault_isolation_enabled: false
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: ins_gnss_fi
    observes: [sensors]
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
    observes: [sensors, ins_gnss_fi]
    params: {file: ../params/ndt_matcher.yaml, solution_name: ndt, prior: nav_state,
             prior_source: ins_gnss_fi}
  - module: libins_ndt_fdie_ndt_matcher.so
    class_name: ins_ndt_fdie::NdtMatcher
    name: ndt_fdi
    observes: [sensors, ins_gnss_fi]
    params: {file: ../params/ndt_matcher.yaml, solution_name: ndt_fdi, prior: nav_state,
             prior_source: ins_gnss_fi, mapping_fdi: true}
  - module: libins_ndt_fdie_fdie_arbitrator.so
    class_name: ins_ndt_fdie::FdieArbitrator
    name: fde
    observes: [ins_gnss_fi, ndt]
    params: {file: ../params/fdie_arbitrator.yaml, solution_name: ndt_fde,
             nav_state_source: ins_gnss_fi, scan_match_source: ndt}
  - module: libins_ndt_fdie_fdie_arbitrator.so
    class_name: ins_ndt_fdie::FdieArbitrator
    name: fdie
    observes: [ins_gnss_fi, ndt_fdi]
    params: {file: ../params/fdie_arbitrator.yaml, solution_name: ndt_fdie,
             nav_state_source: ins_gnss_fi, scan_match_source: ndt_fdi}
  # Beyond Table 6: the LiDAR-aided EKF of ins_gnss_lidar.yaml (its own matcher and FDE, the
  # loop filter -> matcher -> FDE -> filter).
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: ins_gnss_lidar
    observes: [sensors, fdie_aided]
    params:
      file: ../params/ins_gnss_filter.yaml
      solution_name: ins_gnss_lidar
      lidar_motion_source: fdie_aided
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
  - module: libins_ndt_fdie_ndt_matcher.so
    class_name: ins_ndt_fdie::NdtMatcher
    name: ndt_aided
    observes: [sensors, ins_gnss_lidar]
    params: {file: ../params/ndt_matcher.yaml, solution_name: ndt_aided, prior: nav_state,
             prior_source: ins_gnss_lidar, write_per_scan_csv: false}
  - module: libins_ndt_fdie_fdie_arbitrator.so
    class_name: ins_ndt_fdie::FdieArbitrator
    name: fdie_aided
    observes: [ins_gnss_lidar, ndt_aided]
    params: {file: ../params/fdie_arbitrator.yaml, solution_name: ndt_fde_aided,
             nav_state_source: ins_gnss_lidar, scan_match_source: ndt_aided,
             write_decisions_csv: false,
             fde: {ndt_position_std_floor_m: 0.5, ndt_attitude_std_floor_deg: 1.0}}
