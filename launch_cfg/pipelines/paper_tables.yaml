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
      filter:                       # as ins_gnss_fi above
        imu_saturation_min_duration_s: 0.2   # a flat top this long is a saturated axis
        imu_grade: tactical
        gnss_noise_scale_adaptive: true
        gnss_position_test: horizontal_vertical
        imu_mounting_sigma_deg: 3
        lockout_readmission: by_cause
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
