# INS/GNSS loosely coupled EKF without fault isolation (paper Table 4, left column).
#   ins_ndt_fdie run --pipeline launch_cfg/pipelines/ins_gnss.yaml --bag B --reference R --out DIR
# Consumer-grade IMU preset, as the real recordings' IMUs (params default: tactical).
# The IMU's pitch/yaw mounting in the vehicle is estimated (imu_mounting_sigma_deg), so NHC holds.
name: ins_gnss
datum: {source: first_fix}
solutions: {primary: ins_gnss}
inputs:
  topics: {imu: /imu/data, gnss_fix: /gnss/fix, gnss_velocity: /gnss/vel, wheel_speed: /vehicle/speed}
  required: [imu, gnss_fix]
  reorder_window_s: 0.5
plugins:
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: ins_gnss
    params:
      file: ../params/ins_gnss_filter.yaml
      solution_name: ins_gnss
      filter: {fault_isolation_enabled: false, imu_grade: consumer, imu_mounting_sigma_deg: 3, imu_saturation_min_duration_s: 0.2}
