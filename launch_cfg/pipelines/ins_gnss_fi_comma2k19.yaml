# ins_gnss_fi.yaml with the comma2k19 device's speed timing: its CAN speed (/vehicle/speed) is
# 0.08 s behind the phone IMU (cross-correlation of the speed's derivative with the forward
# accelerometer, corr 0.83; the fixes' speed is in step with the IMU within 0.01 s). A property
# of the logger, not of one drive; measure it again for other hardware (vehicle_speed_latency_s).
#
# INS/GNSS with and without fault isolation, and the RTS-smoothed FI solution (paper Table 4).
# trajectory.csv is the real-time INS/GNSS+FI solution; trajectory_ins_gnss.csv (no FI),
# trajectory_rts.csv (smoothed, for mapping) and trajectory_gnss_only.csv the others.
# Consumer-grade IMU preset (the real recordings' phone/MEMS IMUs; the tactical PwrPak7 preset
# of the paper's Table 2 is the params default, used with the simulator). NHC always; vehicle speed whenever the bag has /vehicle/speed.
# The IMU's pitch/yaw mounting in the vehicle is estimated from NHC and speed
# (imu_mounting_sigma_deg: a phone or dashcam sits degrees off the direction of travel).
#   ins_ndt_fdie run --pipeline launch_cfg/pipelines/ins_gnss_fi.yaml --bag B --reference R --out DIR
name: ins_gnss_fi_comma2k19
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
      filter: {fault_isolation_enabled: false, imu_grade: consumer, imu_mounting_sigma_deg: 3, vehicle_speed_latency_s: 0.08, imu_saturation_min_duration_s: 0.2}
  - module: libins_ndt_fdie_ins_gnss_filter.so
    class_name: ins_ndt_fdie::InsGnssFilter
    name: ins_gnss_fi
    params:
      file: ../params/ins_gnss_filter.yaml
      solution_name: ins_gnss_fi
      rts_solution_name: rts
      filter: {imu_grade: consumer, imu_mounting_sigma_deg: 3, vehicle_speed_latency_s: 0.08, imu_saturation_min_duration_s: 0.2}
