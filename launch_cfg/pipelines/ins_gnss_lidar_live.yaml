# The primary pipeline as a vehicle runs it (localization.launch, localization_split.launch):
# ins_gnss_lidar.yaml without the offline RTS smoother of its baseline filter. The smoother
# stores the whole forward pass to smooth it at the end of the drive, so a live host that ran
# it would grow without bound with the drive (bench/results/soak_urban_loop.md: without it RSS
# and per-scan time stay flat over 30 min). Everything else is ins_gnss_lidar.yaml, line for
# line; test_live_pipeline_file.py checks it, so a change there must be made here too.
#   roslaunch ins_ndt_fdie localization.launch   (this file is its default pipeline)
name: ins_gnss_lidar_live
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
      filter:                       # as ins_gnss_fi_tactical.yaml (urban GNSS, tactical IMU)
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
      filter:                       # the same filter, not aided
        imu_saturation_min_duration_s: 0.2   # a flat top this long is a saturated axis
        imu_grade: tactical
        gnss_noise_scale_adaptive: true
        gnss_position_test: horizontal_vertical
        imu_mounting_sigma_deg: 3
        lockout_readmission: by_cause
  # The integrity monitor's GNSS-excluded sub-filter: the same IMU, vehicle constraints and
  # LiDAR motions (the FDE's accepted registrations) as the aided filter, GNSS fused only
  # until 30 s after the alignment (to align the heading), never afterwards; its solution
  # ins_lidar starts then.
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: ins_lidar
    observes: [sensors, fdie]
    params:
      file: ../params/ins_gnss_filter.yaml
      solution_name: ins_lidar
      write_decisions_csv: false
      lidar_motion_source: fdie
      gnss_fusion: alignment_only
      gnss_excluded_after_alignment_s: 30
      filter:                       # as the aided filter's
        imu_saturation_min_duration_s: 0.2
        imu_grade: tactical
        gnss_noise_scale_adaptive: true
        gnss_noise_scale_learn_from: gate_passed
        lidar_motion_noise_scale_adaptive: true
        gnss_position_test: horizontal_vertical
        imu_mounting_sigma_deg: 3
        lockout_readmission: by_cause
        lockout_min_duration_s: 30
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
  - module: libins_ndt_fdie_integrity_monitor.so
    class_name: ins_ndt_fdie::IntegrityMonitor
    name: integrity
    observes: [ins_gnss_lidar, ins_gnss_fi, ins_lidar, fdie]
    params:
      file: ../params/integrity_monitor.yaml  # integrity_ins_gnss_lidar.csv: PLs, alerts, events
      gnss_excluded_solution: ins_lidar
  # The same levels without the GNSS fault mode (the LiDAR-excluded sub-filter only), for
  # comparison: they do not cover a GNSS fault the filters' gates miss.
  - module: libins_ndt_fdie_integrity_monitor.so
    class_name: ins_ndt_fdie::IntegrityMonitor
    name: integrity_lidar_mode_only
    observes: [ins_gnss_lidar, ins_gnss_fi, fdie]
    params:
      file: ../params/integrity_monitor.yaml
      csv_file_name: integrity_ins_gnss_lidar_lidar_mode_only.csv
