# DynamicMap: the sliding-window local OctoMap for planners and the drive map (paper Fig. 10).
# These are the defaults of plugins/dynamic_map/dynamic_map_params.h (a test keeps them equal).
solution: ''                  # NavSolution placing the scans ('' = the pipeline's primary)
max_pose_gap_s: 0.15          # [s] scans between epochs farther apart (not accepted) are skipped
max_scan_wait_s: 1.0          # [s] a scan waits at most this for poses past its sweep end
max_pending_scans: 50         # more waiting scans: the oldest is dropped (counted)
frame_id: map                 # frame of the published maps
base_frame: base_link         # a static transform base_frame <- lidar_frame in the data
lidar_frame: velodyne         #   replaces the lever arm and boresight below
lever_arm_body_to_lidar_m: [0.0, 0.0, 1.8]
boresight_body_to_lidar_rpy_deg: [0.0, 0.0, 0.0]
deskew: true                  # undistort each sweep with the solution's motion
min_range_m: 1.5              # [m] closer returns are not inserted
max_range_m: 40.0             # [m] farther returns are not inserted (nor their rays)
body_box_min_m: [-2.5, -1.1, -2.5]   # [m] the vehicle's own body in the sensor frame
body_box_max_m: [2.5, 1.1, 0.3]
local_map:
  map:
    resolution_m: 0.2
    hit_probability: 0.7       # OctoMap's sensor model
    miss_probability: 0.4
    clamp_min_probability: 0.12
    clamp_max_probability: 0.88  # log-odds 2: unknown 2 s after the last observation
    stop_after_cleared_cells: 0  # 0: every ray runs to the sensor (see the header)
    protect_grazed_layer_min_drop_m: 1.2  # [m] rays to endpoints this far below the sensor
                                          # keep the endpoint's height layer (the ground)
  radius_m: 40.0               # [m] cells farther (x-y) from the vehicle are dropped
  max_scans: 0                 # cells not observed in the last N scans are dropped (0: off)
  decay_log_odds_per_s: 1.0    # [1/s] toward unknown for cells not observed again
  forget_interval_s: 1.0       # [s] how often radius, window and decay forgetting run
drive_map:
  enabled: true
  map:
    resolution_m: 0.4
    hit_probability: 0.7
    miss_probability: 0.4
    clamp_min_probability: 0.12
    clamp_max_probability: 0.97
    stop_after_cleared_cells: 0
    protect_grazed_layer_min_drop_m: 1.2
  solution: ''                 # e.g. rts ('' = the local map's solution)
  max_pose_gap_s: 1.0          # [s] drive epochs around a scan: their correction interpolated
  file_stem: ''                # maps/<file_stem>.bt ... ('' = the output folder's name)
