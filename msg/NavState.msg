# An estimated state of the vehicle body in the local ENU frame `map` (REP-103/105).
# header.stamp: the state's time; header.frame_id: the map frame.
Header header
string child_frame_id              # the body frame (base_link), FLU
string source                      # the plugin instance or solution that estimated it
geometry_msgs/Point position       # [m] ENU, in the map frame
geometry_msgs/Vector3 velocity     # [m/s] ENU
geometry_msgs/Quaternion attitude  # body FLU -> ENU
# Covariance of [position(3), velocity(3), attitude error(3)] in ENU (m, m/s, rad), 9x9 row
# major; a negative diagonal entry means unknown.
float64[81] covariance
# Covariance of the pose [x y z rot_x rot_y rot_z] as in geometry_msgs/PoseWithCovariance
# (the position and attitude blocks of `covariance`).
float64[36] pose_covariance
bool biases_known                  # false: the fields below are zero
geometry_msgs/Vector3 accelerometer_bias  # [m/s^2] body
geometry_msgs/Vector3 gyroscope_bias      # [rad/s] body
uint8 STATUS_UNKNOWN=0
uint8 STATUS_VELOCITY_AND_ATTITUDE=1   # a full navigation state
uint8 STATUS_POSITION_ONLY=2           # velocity and attitude not estimated
uint8 status
