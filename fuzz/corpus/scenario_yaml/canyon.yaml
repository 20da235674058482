# Urban canyon: a loop around one block with tall buildings on both sides (GNSS blockage, NLOS).
name: canyon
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
lidar:
  azimuth_step_deg: 0.4      # the bag budget (0.2 deg: twice the points)
