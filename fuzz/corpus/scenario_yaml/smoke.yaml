# A short drive (~13 s, bag <= 30 MB) for tests: stand still, a canyon street, then turn
# through a busy intersection (cross traffic, pedestrians) into an ordinary street.
name: smoke
seed: 7
world:
  streets_x: 3
  streets_y: 3
  block_pitch_m: 80.0
  street_width_m: 14.0
  vehicles_per_intersection: 2
  pedestrians_per_intersection: 2
route:
  start_m: [58.0, 0.0]
  closed: false
  initial_static_s: 1.0
  max_longitudinal_accel_mps2: 2.5
  max_jerk_mps3: 3.0
  final_static_s: 0.5
  stop_duration_s: 0.0
  legs:
    - {to_m: [80.0, 0.0], type: canyon, max_speed_mps: 10.0}
    - {to_m: [80.0, 20.0], type: intersection_dynamic, max_speed_mps: 12.0}
lidar:
  azimuth_step_deg: 0.4
