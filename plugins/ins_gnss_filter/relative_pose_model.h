/** @brief Measurement model of a relative pose between two cloned poses (LiDAR odometry). */
#pragma once

#include "pose_clones.h"

#include <Eigen/Geometry>

namespace ins_ndt_fdie::ins {

/** The pose of the body at t_to in the body frame at t_from (internal FRD axes). */
struct RelativePose {
  Eigen::Vector3d translation_frd_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation_frd = Eigen::Matrix3d::Identity();  ///< C_from^T C_to
  /** Of [translation error (m), rotation error (rad)], both in the `from` body's FRD axes;
   *  the rotation error left-multiplies (rotation_meas = Exp(e) rotation_true). */
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

/**
 * The relative pose between two body poses of the map frame (ENU, body FLU), with the
 * registration covariance of `to` ([translation, rotation] in map axes at the body origin)
 * expressed in the `from` body's FRD axes: the error of the motion is the registration error
 * of the later scan against a window that holds the earlier one.
 */
RelativePose relativePoseFromMap(const Eigen::Isometry3d& from_body_in_map,
                                 const Eigen::Isometry3d& to_body_in_map,
                                 const Eigen::Matrix<double, 6, 6>& to_covariance_map);

/** nu = [dp_meas - C_i^T d, Log(dR_meas (C_i^T C_j)^T)], H on clones i and j, R. */
struct CloneMeasurement {
  Eigen::VectorXd innovation;
  Eigen::MatrixXd jacobian;  ///< 6 x (6 n clones)
  Eigen::MatrixXd noise;
};

/**
 * Linearized about the clones' nominal poses (C_true = Exp(dphi) C, r_true = r + dr, NED):
 *   dp = C_i^T (r_j - r_i):  H = [-C_i^T, C_i^T [d x], C_i^T, 0]  for [dr_i, dphi_i, dr_j, dphi_j]
 *   dR = C_i^T C_j:          H = J_r^-1(nu_rot) [0, -C_i^T, 0, C_i^T]
 * with d = r_j - r_i in the NED axes at clone i.
 */
CloneMeasurement relativePoseMeasurement(const PoseClones& clones, int from, int to,
                                         const RelativePose& measured);

}  // namespace ins_ndt_fdie::ins
