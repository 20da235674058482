# Weak geometry: a long straight wide road between open fields, only sparse poles (NDT degeneracy).
name: feature_poor
seed: 13
world:
  streets_x: 8
  streets_y: 2
  block_pitch_m: 100.0
  street_width_m: 24.0
route:
  start_m: [20.0, 0.0]
  closed: false
  legs:
    - {to_m: [700.0, 0.0], type: feature_poor, max_speed_mps: 15.0}
lidar:
  azimuth_step_deg: 0.4      # the bag budget (0.2 deg: twice the points)
