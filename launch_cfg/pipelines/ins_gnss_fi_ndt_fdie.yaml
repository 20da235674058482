# The paper's Table 6 row, INS/GNSS+FI -> P2D-NDT + FDI (2.4.1) -> FDE (2.4.2): the matcher runs
# the mapping FDI on every registered scan before it enters the window (height and roll change
# against the prior's change over the same interval, Fig. 6); per scan the FdieArbitrator keeps
# the NDT pose when it is healthy, consistent with the INS/GNSS+FI state (6-DoF chi-square test
# with the calibrated NDT covariance) and the more accurate of the two, else the INS/GNSS+FI
# state; trajectory.csv is that choice (ndt_fdie), fdie_decisions_ndt_fdie.csv every decision.
#   ins_ndt_fdie run --pipeline launch_cfg/pipelines/ins_gnss_fi_ndt_fdie.yaml --scenario S.yaml --out DIR
name: ins_gnss_fi_ndt_fdie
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
    name: ndt_fdi
    params:
      file: ../params/ndt_matcher.yaml
      solution_name: ndt_fdi
      prior: nav_state
      prior_source: ins_gnss_fi
      mapping_fdi: true
      # ScanMatch::covariance as the NDT pose's deviation from its INS/GNSS prior (the FDE's
      # ndt_covariance: relative_to_prior): the NDT's error is mostly the prior's (horizontal
      # error correlation 0.7-0.9; the prior is each scan's guess and unconverged scans enter the
      # window at it), so the deviation is what the FDE can test. The scaled registration
      # covariance, 0.2 m horizontal and 0.5 m vertical floors, no growth with the distance since
      # the window began (the deviation does not grow with it). Calibrated on seeds 7 and 9,
      # checked on the others: bench/results/fde_calibration_urban_loop.md.
      pose_covariance: {position_floor_m: 0.2, vertical_floor_m: 0.5, position_drift_per_m: 0.0}
  - module: libins_ndt_fdie_fdie_arbitrator.so
    class_name: ins_ndt_fdie::FdieArbitrator
    name: fdie
    params:
      file: ../params/fdie_arbitrator.yaml
      solution_name: ndt_fdie
      nav_state_source: ins_gnss_fi
      scan_match_source: ndt_fdi
      fde: {ndt_covariance: relative_to_prior}
