# bench fdie sweep of the LiDAR-aided EKF (bench/results/aided_ekf_sweep_urban_loop.md):
#   ins_ndt_fdie bench fdie --scenario launch_cfg/scenarios/urban_loop.yaml --seeds own,1-10 \
#     --pipeline launch_cfg/pipelines/aided_ekf_sweep.yaml --out DIR
# a_gp_in (+ ndt_a_gp_in, fde_a_gp_in): the aided filter of ins_gnss_lidar.yaml (GNSS noise
# scale learnt from gate-passed fixes, inflate_noise re-admission) with its own NDT and FDE;
# ins_gnss_fi (+ rts): the unaided baseline of ins_gnss_lidar.yaml; fi_gp_in: the unaided filter
# with the aided filter's GNSS rules (does the rule help without the LiDAR?).
name: aided_ekf_sweep
datum: {source: first_fix}
solutions: {primary: a_gp_in, baseline: ins_gnss_fi}
inputs:
  topics: {imu: /imu/data, gnss_fix: /gnss/fix, gnss_velocity: /gnss/vel, wheel_speed: /vehicle/speed,
           lidar: /velodyne_points}
  required: [imu, gnss_fix, lidar]
  reorder_window_s: 0.5
plugins:
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: ins_gnss_fi
    observes: [sensors]
    params:
      file: ../params/ins_gnss_filter.yaml
      solution_name: ins_gnss_fi
      rts_solution_name: rts
      filter:
        imu_saturation_min_duration_s: 0.2   # a flat top this long is a saturated axis
        imu_grade: tactical
        gnss_noise_scale_adaptive: true
        gnss_position_test: horizontal_vertical
        imu_mounting_sigma_deg: 3
        lockout_readmission: by_cause
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: fi_gp_in
    observes: [sensors]
    params:
      file: ../params/ins_gnss_filter.yaml
      solution_name: fi_gp_in
      filter:
        imu_saturation_min_duration_s: 0.2   # a flat top this long is a saturated axis
        imu_grade: tactical
        gnss_noise_scale_adaptive: true
        gnss_position_test: horizontal_vertical
        imu_mounting_sigma_deg: 3
        lockout_readmission: inflate_noise
        gnss_noise_scale_learn_from: gate_passed
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: a_gp_in
    observes: [sensors, fdie_a_gp_in]
    params:
      file: ../params/ins_gnss_filter.yaml
      solution_name: a_gp_in
      write_decisions_csv: true
      lidar_motion_source: fdie_a_gp_in
      filter:
        imu_saturation_min_duration_s: 0.2   # a flat top this long is a saturated axis
        imu_grade: tactical
        gnss_noise_scale_adaptive: true
        gnss_position_test: horizontal_vertical
        imu_mounting_sigma_deg: 3
        lockout_readmission: inflate_noise
        gnss_noise_scale_learn_from: gate_passed
  - module: libins_ndt_fdie_ndt_matcher.so
    class_name: ins_ndt_fdie::NdtMatcher
    name: ndt_a_gp_in
    observes: [sensors, a_gp_in]
    params:
      file: ../params/ndt_matcher.yaml
      solution_name: ndt_a_gp_in
      write_per_scan_csv: false
      prior: nav_state
      prior_source: a_gp_in
  - module: libins_ndt_fdie_fdie_arbitrator.so
    class_name: ins_ndt_fdie::FdieArbitrator
    name: fdie_a_gp_in
    observes: [a_gp_in, ndt_a_gp_in]
    params:
      file: ../params/fdie_arbitrator.yaml
      solution_name: fde_a_gp_in
      write_decisions_csv: true
      nav_state_source: a_gp_in
      scan_match_source: ndt_a_gp_in
      fde:
        ndt_position_std_floor_m: 0.5
        ndt_attitude_std_floor_deg: 1.0
