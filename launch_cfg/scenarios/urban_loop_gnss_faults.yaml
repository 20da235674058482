# urban_loop.yaml (same world, route, seed and sensors) with injected GNSS faults on the
# receiver output, the stress drive of the integrity and LiDAR-aided EKF issues. The bag and the
# live source deliver the faulty fixes; reference.csv stays the truth; `sim` writes the windows
# to faults.csv (UTC) beside segments.csv.
# Segments of urban_loop (s from the start): open_sky 0-32.8 (moving from 10), feature_poor
# 32.8-55.1, intersection_dynamic 55.1-88.0, canyon 88.0-101.1, tunnel 101.1-115.3, canyon
# 115.3-143.8, intersection_dynamic 143.8-177.2, open_sky 177.2-205.6, feature_poor 205.6-234.0,
# open_sky 234.0-253.2.
# Jumps of 5, 10, 20, 40 m for 5 s in open sky, each followed by >= 10 s without a fault (the
# 10 s after the 5 m and the 20 m jump end in feature_poor, which has open sky for GNSS); the
# first starts at 24 s, after the filters have initialised (~17 s on this drive). The
# canyon-tunnel-canyon stretch is 55.8 s long, so the 60 s outage starts at the canyon entry and
# ends 4.7 s into the following intersection.
name: urban_loop_gnss_faults
seed: 20240601
duration_s: 0            # 0: the whole route
world:
  procedural_blocks: true
  grid_origin_m: [-110.0, -110.0]  # one ring of blocks around the route
  streets_x: 8           # north-south streets at x = -110, 0, 110, ..., 660
  streets_y: 6           # east-west streets at y = -110, 0, 110, ..., 440
  block_pitch_m: 110.0
  street_width_m: 16.0
  sidewalk_m: 3.0
  canyon_height_min_m: 35.0
  canyon_height_max_m: 80.0
  city_height_min_m: 10.0
  city_height_max_m: 30.0
  low_height_min_m: 4.0
  low_height_max_m: 9.0
  tunnel_clearance_m: 5.0
  trench_x_m: 385.0      # a ravine between the streets x = 330 and x = 440, bridged
  trench_width_m: 20.0
  trench_depth_m: 6.0
  vehicles_per_intersection: 2
  pedestrians_per_intersection: 3
  cross_traffic_speed_mps: 9.0
  pedestrian_speed_mps: 1.3
  ground_ramps:          # north-south streets climb 3 m between y = 115 and y = 215
    - {axis: y, at_m: 165.0, rise_m: 3.0, length_m: 100.0}
route:
  start_m: [55.0, 0.0]   # mid-street, heading east
  closed: true
  laps: 1
  turn_radius_m: 12.0
  turn_transition_m: 14.0
  max_lateral_accel_mps2: 2.0
  max_longitudinal_accel_mps2: 1.2
  max_jerk_mps3: 1.0
  initial_static_s: 10.0
  final_static_s: 5.0
  stop_duration_s: 6.0
  stop_before_intersection_m: 15.0
  legs:
    - {to_m: [220.0, 0.0], type: open_sky, max_speed_mps: 13.0}
    - {to_m: [440.0, 0.0], type: feature_poor, max_speed_mps: 15.0}   # crosses the bridge
    - {to_m: [440.0, 110.0], type: intersection_dynamic, max_speed_mps: 10.0}
    - {to_m: [440.0, 220.0], type: canyon, max_speed_mps: 11.0}       # climbs 3 m
    - {to_m: [440.0, 330.0], type: tunnel, max_speed_mps: 12.0}
    - {to_m: [220.0, 330.0], type: canyon, max_speed_mps: 11.0}       # crosses the bridge
    - {to_m: [220.0, 220.0], type: intersection_dynamic, max_speed_mps: 10.0}
    - {to_m: [0.0, 220.0], type: open_sky, max_speed_mps: 13.0}
    - {to_m: [0.0, 0.0], type: feature_poor, max_speed_mps: 15.0}     # descends 3 m
    - {to_m: [55.0, 0.0], type: open_sky, max_speed_mps: 13.0}
vehicle:
  body_height_above_road_m: 0.6
  roll_per_lateral_accel_deg: 0.5
  pitch_per_longitudinal_accel_deg: 0.4
  vibration_amplitude_deg: 0.08
  vibration_frequency_hz: 1.6
lidar:
  rate_hz: 10.0
  azimuth_step_deg: 0.4
  max_range_m: 100.0
  min_range_m: 1.0
  range_noise_std_m: 0.02
  dropout_probability: 0.01
  range_at_10pct_reflectivity_m: 80.0
  intensity_noise_std: 2.0
  sweep_start_azimuth_deg: 180.0
  lever_arm_body_to_lidar_m: [0.3, 0.0, 1.3]
  boresight_body_to_lidar_deg: [0.3, -0.2, 0.5]
  produce_undistorted: true
  frame_id: velodyne
gnss:
  faults:
    - {type: jump, start_s: 24.0, duration_s: 5.0, east_m: 0.0, north_m: 5.0, up_m: 0.0}
    - {type: outage, start_s: 88.5, duration_s: 60.0}
    - {type: jump, start_s: 178.0, duration_s: 5.0, east_m: -10.0, north_m: 0.0, up_m: 0.0}
    - {type: jump, start_s: 193.0, duration_s: 5.0, east_m: 12.0, north_m: 0.0, up_m: 16.0}
    - {type: jump, start_s: 236.0, duration_s: 5.0, east_m: 24.0, north_m: -32.0, up_m: 0.0}
