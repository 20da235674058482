# The offline (mapping) solution: INS/GNSS+FI forward pass, then the RTS smoother.
#   ins_ndt_fdie run --pipeline launch_cfg/pipelines/ins_gnss_rts.yaml --bag B --reference R --out DIR
# Consumer-grade IMU preset, as the real recordings' IMUs (params default: tactical).
# The IMU's pitch/yaw mounting in the vehicle is estimated (imu_mounting_sigma_deg), so NHC holds.
name: ins_gnss_rts
datum: {source: first_fix}
solutions: {primary: rts, baseline: ins_gnss_fi}
inputs:
  topics: {imu: /imu/data, gnss_fix: /gnss/fix, gnss_velocity: /gnss/vel, wheel_speed: /vehicle/speed}
  required: [imu, gnss_fix]
  reorder_window_s: 0.5
plugins:
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: ins_gnss_fi
    params:
      file: ../params/ins_gnss_filter.yaml
      solution_name: ins_gnss_fi
      rts_solution_name: rts
      filter: {imu_grade: consumer, imu_mounting_sigma_deg: 3, imu_saturation_min_duration_s: 0.2}
