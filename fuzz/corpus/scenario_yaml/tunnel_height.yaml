# Height changes: a bridge over a ravine, a 4 m climb, then a tunnel (no sky, NDT height drift).
name: tunnel_height
seed: 19
world:
  streets_x: 3
  streets_y: 4
  block_pitch_m: 110.0
  trench_x_m: 55.0
  trench_width_m: 15.0
  trench_depth_m: 6.0
  ground_ramps:
    - {axis: y, at_m: 55.0, rise_m: 4.0, length_m: 90.0}
route:
  start_m: [10.0, 0.0]
  closed: false
  legs:
    - {to_m: [110.0, 0.0], type: open_sky, max_speed_mps: 12.0}
    - {to_m: [110.0, 110.0], type: open_sky, max_speed_mps: 12.0}
    - {to_m: [110.0, 330.0], type: tunnel, max_speed_mps: 12.0}
lidar:
  azimuth_step_deg: 0.4      # the bag budget (0.2 deg: twice the points)
