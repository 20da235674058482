# The canyon loop with the GNSS errors of a real urban drive: on the canyon legs the u-blox F9P
# fix errors of UrbanNav-HK-Medium-Urban-1 (Tsim Sha Tsui; fix minus the SPAN-CPT reference,
# 1 Hz, gaps = the receiver's outages) replace the sky model's. The series was written by
# `ins_ndt_fdie run --pipeline launch_cfg/pipelines/gnss_only.yaml` on ../shared/data/real/
# urbannav_hk_tst (errors_gnss_only.csv, E/N/U columns kept). Data: Hsu et al., "UrbanNav: an
# open-sourced multisensory dataset for benchmarking positioning algorithms designed for urban
# areas", ION GNSS+ 2021 (u-blox log via FusionFly, MIT; reference via SLAM-GT-Tool-RTK2TUM).
name: canyon_urbannav
seed: 11
world:
  streets_x: 4
  streets_y: 4
  block_pitch_m: 110.0
  street_width_m: 14.0
  sidewalk_m: 2.0
  canyon_height_min_m: 50.0
  canyon_height_max_m: 110.0
route:
  start_m: [165.0, 110.0]
  closed: true
  legs:
    - {to_m: [220.0, 110.0], type: canyon, max_speed_mps: 10.0}
    - {to_m: [220.0, 220.0], type: canyon, max_speed_mps: 10.0}
    - {to_m: [110.0, 220.0], type: canyon, max_speed_mps: 10.0}
    - {to_m: [110.0, 110.0], type: canyon, max_speed_mps: 10.0}
    - {to_m: [165.0, 110.0], type: canyon, max_speed_mps: 10.0}
gnss:
  replay_error_series_csv: recorded/urbannav_hk_tst_ublox_errors.csv
  replay_on_segment: canyon
  replay_time_offset_s: 120.0   # into the drive, where the street narrows
lidar:
  azimuth_step_deg: 0.4      # the bag budget (0.2 deg: twice the points)
