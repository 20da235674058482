# Paper Table 4 with the tactical-grade IMU preset (NovAtel PwrPak7, paper Table 2; the params
# default): INS/GNSS+FI (primary, real time), INS/GNSS without fault isolation (baseline), the
# RTS-smoothed FI solution and GNSS only. For bags whose IMU is tactical grade, e.g. the IMU
# that `ins_ndt_fdie bench ins_urbannav` generates from the UrbanNav SPAN-CPT reference with
# the real u-blox fixes. Both filters differ only in fault_isolation_enabled:
# - gnss_noise_scale_adaptive: u-blox NavSatFix covariances are (HDOP x 0.1 m)² for DGPS fixes,
#   ~30x too small in sigma in an urban canyon; the scale is estimated from the innovations,
#   one per fix status (the log's few single-point fixes report (HDOP x 4 m)², about right).
# - gnss_position_test: horizontal_vertical: NLOS height errors do not discard the horizontal.
# - imu_mounting_sigma_deg: the IMU's pitch/yaw boresight in the vehicle is estimated (the
#   SPAN-CPT body axes sit ~1.2 deg off the direction of travel), so NHC holds.
# - lockout_readmission: by_cause: after a run of rejected fixes that began with the covariance
#   at its gate-pass level (a stop on frozen multipath, an NLOS street) the guard re-admits with
#   an inflated R, not an inflated covariance (that is kept for re-admissions after outages); it
#   assumes an INS that cannot drift past the gate within the run: a tactical one.
# - gnss_noise_scale_bootstrap: own_epoch: until the scale has its first epochs, each fix is
#   judged by its own innovation too (UrbanNav's first DGPS fix is 4.4 m off with a 7 cm sigma;
#   with the receiver's R the filter jumped onto it and kept the error for a minute).
# - ZIHR (the params default) observes the gyro bias from the mean vertical rate of each second
#   at rest; it does not measure the heading, so it cannot make it overconfident.
# NHC always; vehicle speed whenever the bag has /vehicle/speed.
#   ins_ndt_fdie run --pipeline launch_cfg/pipelines/ins_gnss_fi_tactical.yaml --bag B --reference R --out DIR
name: ins_gnss_fi_tactical
datum: {source: first_fix}
solutions: {primary: ins_gnss_fi, baseline: ins_gnss}
inputs:
  topics: {imu: /imu/data, gnss_fix: /gnss/fix, gnss_velocity: /gnss/vel, wheel_speed: /vehicle/speed}
  required: [imu, gnss_fix]
  reorder_window_s: 0.5
plugins:
  - module: libins_ndt_fdie_gnss_only.so
    class_name: ins_ndt_fdie::GnssOnly
    name: gnss_only
    params: {file: ../params/gnss_only.yaml}
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: ins_gnss
    params:
      file: ../params/ins_gnss_filter.yaml
      solution_name: ins_gnss
      filter:
        imu_saturation_min_duration_s: 0.2   # a flat top this long is a saturated axis
        fault_isolation_enabled: false
        imu_grade: tactical
        gnss_noise_scale_adaptive: true
        gnss_position_test: horizontal_vertical
        imu_mounting_sigma_deg: 3
        lockout_readmission: by_cause
        gnss_noise_scale_bootstrap: own_epoch
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: ins_gnss_fi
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
        gnss_noise_scale_bootstrap: own_epoch
