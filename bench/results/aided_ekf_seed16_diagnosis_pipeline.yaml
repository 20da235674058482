name: tmp_variants
datum:
  source: first_fix
solutions:
  primary: ins_gnss_lidar
  baseline: ins_gnss_fi
inputs:
  topics:
    imu: /imu/data
    gnss_fix: /gnss/fix
    gnss_velocity: /gnss/vel
    wheel_speed: /vehicle/speed
    lidar: /velodyne_points
  required:
  - imu
  - gnss_fix
  - lidar
  reorder_window_s: 0.5
plugins:
- module: libins_ndt_fdie_ins_gnss_filter.so
  class_name: ins_ndt_fdie::InsGnssFilter
  name: ins_gnss_fi
  observes:
  - sensors
  params:
    file: ../params/ins_gnss_filter.yaml
    solution_name: ins_gnss_fi
    rts_solution_name: rts
    filter:
      imu_saturation_min_duration_s: 0.2
      imu_grade: tactical
      gnss_noise_scale_adaptive: true
      gnss_position_test: horizontal_vertical
      imu_mounting_sigma_deg: 3
      lockout_readmission: by_cause
    write_decisions_csv: true
- module: libins_ndt_fdie_ins_gnss_filter.so
  class_name: ins_ndt_fdie::InsGnssFilter
  name: ins_gnss_lidar
  observes:
  - sensors
  - fdie_ins_gnss_lidar
  params:
    file: ../params/ins_gnss_filter.yaml
    solution_name: ins_gnss_lidar
    write_decisions_csv: true
    lidar_motion_source: fdie_ins_gnss_lidar
    filter:
      imu_saturation_min_duration_s: 0.2
      imu_grade: tactical
      gnss_noise_scale_adaptive: true
      gnss_noise_scale_learn_from: gate_passed
      lidar_motion_noise_scale_adaptive: true
      gnss_position_test: horizontal_vertical
      imu_mounting_sigma_deg: 3
      lockout_readmission: by_cause
      lockout_min_duration_s: 30
      gnss_correlated_error_fraction: 0.25
      gnss_correlated_error_time_constant_s: 20
- module: libins_ndt_fdie_ndt_matcher.so
  class_name: ins_ndt_fdie::NdtMatcher
  name: ndt_ins_gnss_lidar
  observes:
  - sensors
  - ins_gnss_lidar
  params:
    file: ../params/ndt_matcher.yaml
    solution_name: ndt_ins_gnss_lidar
    prior: nav_state
    prior_source: ins_gnss_lidar
- module: libins_ndt_fdie_fdie_arbitrator.so
  class_name: ins_ndt_fdie::FdieArbitrator
  name: fdie_ins_gnss_lidar
  observes:
  - ins_gnss_lidar
  - ndt_ins_gnss_lidar
  params:
    file: ../params/fdie_arbitrator.yaml
    solution_name: fde_ins_gnss_lidar
    nav_state_source: ins_gnss_lidar
    scan_match_source: ndt_ins_gnss_lidar
    fde:
      ndt_position_std_floor_m: 0.5
      ndt_attitude_std_floor_deg: 1.0
- module: libins_ndt_fdie_ins_gnss_filter.so
  class_name: ins_ndt_fdie::InsGnssFilter
  name: noise_scaled
  observes:
  - sensors
  - fdie_noise_scaled
  params:
    file: ../params/ins_gnss_filter.yaml
    solution_name: noise_scaled
    write_decisions_csv: true
    lidar_motion_source: fdie_noise_scaled
    filter:
      imu_saturation_min_duration_s: 0.2
      imu_grade: tactical
      gnss_noise_scale_adaptive: true
      gnss_noise_scale_learn_from: gate_passed
      lidar_motion_noise_scale_adaptive: true
      gnss_position_test: horizontal_vertical
      imu_mounting_sigma_deg: 3
      lockout_readmission: by_cause
      lockout_min_duration_s: 30
      gnss_correlated_error_fraction: 0.25
      gnss_correlated_error_time_constant_s: 20
      gnss_correlated_error_noise_scaled: true
- module: libins_ndt_fdie_ndt_matcher.so
  class_name: ins_ndt_fdie::NdtMatcher
  name: ndt_noise_scaled
  observes:
  - sensors
  - noise_scaled
  params:
    file: ../params/ndt_matcher.yaml
    solution_name: ndt_noise_scaled
    prior: nav_state
    prior_source: noise_scaled
- module: libins_ndt_fdie_fdie_arbitrator.so
  class_name: ins_ndt_fdie::FdieArbitrator
  name: fdie_noise_scaled
  observes:
  - noise_scaled
  - ndt_noise_scaled
  params:
    file: ../params/fdie_arbitrator.yaml
    solution_name: fde_noise_scaled
    nav_state_source: noise_scaled
    scan_match_source: ndt_noise_scaled
    fde:
      ndt_position_std_floor_m: 0.5
      ndt_attitude_std_floor_deg: 1.0
