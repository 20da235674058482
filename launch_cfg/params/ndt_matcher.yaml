# NdtMatcher defaults (plugins/ndt_matcher/ndt_matcher.h); regenerate with
#   ins_ndt_fdie params --class ins_ndt_fdie::NdtMatcher --module libins_ndt_fdie_ndt_matcher.so
# Units are in the key names; see the Params structs for what each one does.
base_frame: base_link
boresight_body_to_lidar_rpy_deg:
  - 0
  - 0
  - 0
constant_velocity_baseline_s: 0.5
fdi:
  average_window_scans: 10
  height_compensation_m: 0.05
  history_timeout_s: 2
  max_height_change_m: 0.3
  max_prior_height_std_m: 0.5
  max_prior_roll_std_deg: 1
  max_roll_change_deg: 1
  roll_compensation_deg: 0.1
geometric_degeneracy:
  degenerate_std_m: 1
  enabled: false
  min_facing_points: 30
ground_height_only: true
initial_guess: prior
lever_arm_body_to_lidar_m:
  - 0
  - 0
  - 1.8
lidar_frame: velodyne
mapping_fdi: false
matcher:
  covariance_scale: 1
  degenerate_curvature_ratio: 0.0001
  hessian: full
  idm_resolutions_m:
    - 4
    - 2
    - 1
  max_correction_m: 5
  max_correction_rad: 0.6
  max_iterations: 30
  max_line_search_evaluations: 8
  max_step_rotation_rad: 0.2
  max_step_translation_m: 1
  min_eigenvalue_ratio: 0.01
  min_nvtl: 0.7
  min_overlap_ratio: 0.3
  min_points_per_voxel: 6
  min_valid_points: 50
  neighbour_search: direct7
  num_threads: 2
  outlier_ratio: 0.55
  overlapping_grids: 1
  rotation_epsilon_rad: 0.0001
  subset_epsilon_scale: 10
  subset_min_curvature_ratio: 0.01
  subset_min_points: 400
  subset_stride: 4
  translation_epsilon_m: 0.001
  window_scans: 5
max_pending_scans: 20
max_scan_wait_s: 0.5
pose_covariance:
  attitude_drift_deg_per_m: 0.0005
  attitude_floor_deg: 0.1
  degenerate_attitude_std_deg: 0.5
  degenerate_attitude_variance_std_deg: 5
  degenerate_position_std_m: 0.05
  degenerate_position_variance_std_m: 5
  position_drift_per_m: 0.002
  position_floor_m: 0.1
  registration_scale: 3
  vertical_floor_m: 0
preprocessing:
  body_box_max_m:
    - 2.5
    - 1.1
    - 0.3
  body_box_min_m:
    - -2.5
    - -1.1
    - -2.5
  deskew: true
  max_range_m: 80
  max_z_m: 30
  min_range_m: 1.5
  min_z_m: -5
  source_ground_voxel_leaf_m: 1
  source_voxel_leaf_m: 0.5
  voxel_leaf_m: 0.3
prior: nav_state
prior_source: ''
restart_deviation_m: 5
selection: auto
selection_rule:
  cluster_min_points: 30
  cluster_tolerance_m: 1.5
  ground_cell_m: 1
  ground_max_step_m: 1
  ground_tolerance_m: 0.25
  pure_ndt_min_along_track_share: 0.6
  pure_ndt_min_clusters: 10
solution_name: ndt
start_max_prior_attitude_std_deg: 0.3
start_max_prior_std_m: 0.5
write_per_scan_csv: true
