# Moving objects: three busy intersections with stops, cross traffic and pedestrians.
name: intersection_dynamic
seed: 17
world:
  streets_x: 5
  streets_y: 3
  block_pitch_m: 100.0
  vehicles_per_intersection: 4
  pedestrians_per_intersection: 6
route:
  start_m: [10.0, 100.0]
  closed: false
  stop_duration_s: 8.0
  legs:
    - {to_m: [100.0, 100.0], type: intersection_dynamic, max_speed_mps: 10.0}
    - {to_m: [200.0, 100.0], type: intersection_dynamic, max_speed_mps: 10.0}
    - {to_m: [300.0, 100.0], type: intersection_dynamic, max_speed_mps: 10.0}
    - {to_m: [390.0, 100.0], type: intersection_dynamic, max_speed_mps: 10.0}
lidar:
  azimuth_step_deg: 0.4      # the bag budget (0.2 deg: twice the points)
