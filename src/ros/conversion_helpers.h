/** @brief Helpers shared by the conversion files of src/ros (not a public header). */
#pragma once

#include <geometry_msgs/Pose.h>

#include <Eigen/Geometry>

namespace ins_ndt_fdie::ros_conversions {

/** Row-major N x N matrix into a message's flat array. */
template <int N, class Array>
void writeMatrix(const Eigen::Matrix<double, N, N>& m, Array& out) {
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c) out[r * N + c] = m(r, c);
}

/** A message's flat row-major array as an N x N matrix. */
template <int N, class Array>
Eigen::Matrix<double, N, N> readMatrix(const Array& in) {
  Eigen::Matrix<double, N, N> m;
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c) m(r, c) = in[r * N + c];
  return m;
}

geometry_msgs::Pose toPose(const Eigen::Isometry3d& t);
Eigen::Isometry3d fromPose(const geometry_msgs::Pose& p);

}  // namespace ins_ndt_fdie::ros_conversions
