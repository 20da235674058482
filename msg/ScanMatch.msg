# The outcome of registering one LiDAR scan against the sliding-window map (the P2D-NDT result).
# header.stamp: the scan start (the pose's time); header.frame_id: the map frame.
Header header
string source                        # the matcher instance
geometry_msgs/Pose pose              # registered body pose in the map frame
geometry_msgs/Pose prior_pose        # the prior the registration started from
float64[36] covariance               # of the pose as an estimate of the truth, [x y z rot_x rot_y rot_z]
float64[36] registration_covariance  # the registration's own against the window, same axes
int32 window_id                      # poses are relative to one map only for equal window_id
bool matched                         # registration ran (false: first scan / empty map)
bool converged
string reason                        # converged | max_iterations | too_few_points | first_scan | ...
string detail                        # the reason explained
string method                        # the chosen method: p2d_ndt | idm_ndt
string selection_reason              # why the method was chosen (cluster count / along-track share)
int32 cluster_count
float64 along_track_share
float64 score
float64 nvtl
float64 overlap_ratio
float64 transformation_probability
float64 min_hessian_eigenvalue
int32 matched_points
int32 iterations
int32 subset_iterations
int32 overlap_iterations
int32 degenerate_directions          # directions the last Newton step left at the guess
int32 points_in
int32 points_used
# [ms] wall time of each step of the scan
float64 deskew_ms
float64 roi_ms
float64 voxel_ms
float64 selection_ms
float64 match_ms
float64 window_update_ms
float64 total_ms
float64 total_cpu_ms
string fdi_height_branch             # mapping FDI branch: kept | prior | average | none
string fdi_roll_branch
