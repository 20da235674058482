/** @brief Input checks and attitude helpers shared by the FDIE arbitrator's FDI and FDE. */
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>

namespace ins_ndt_fdie::fdie {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/**
 * Why a pose cannot be used: "" when it is usable, else not_finite (a NaN/Inf entry) or
 * rotation_not_orthonormal (|R^T R - I| or |det R - 1| above 1e-6).
 */
std::string poseProblem(const Eigen::Isometry3d& pose);

/**
 * Why a covariance cannot be used: "" when it is a finite, symmetric, positive definite
 * matrix; else not_finite, not_symmetric (relative asymmetry above 1e-9 of the largest
 * entry), unknown (a negative diagonal entry: the project's "covariance unknown" mark) or
 * not_positive_definite (smallest eigenvalue <= 1e-15 times the largest, or <= 0).
 */
std::string covarianceProblem(const Eigen::MatrixXd& covariance);

/** printf of up to three numbers into a string (the reasons' and details' text). */
std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0);

/**
 * Why a prior cannot serve as one FDI channel's reference ("" if it can): its pose problem,
 * else (when max_std > 0) its covariance's problem if `prior_std` is NaN, or its standard
 * deviation above max_std; `std_text` prints the standard deviation and the limit.
 */
std::string priorUnusableWhy(const std::string& pose_problem, const Eigen::MatrixXd& covariance,
                             double prior_std, double max_std, const std::string& std_text);

/** Angle wrapped into (-pi, pi]. */
double wrapAngle(double angle_rad);

/**
 * Roll of a body (FLU) -> map (ENU) rotation in the Z-Y-X convention R = Rz(yaw) Ry(pitch)
 * Rx(roll): roll = atan2(R(2,1), R(2,2)), the rotation about the body's forward axis.
 */
double rollOf(const Eigen::Matrix3d& body_to_map);

/** The same rotation with its roll replaced (yaw and pitch kept). */
Eigen::Matrix3d withRoll(const Eigen::Matrix3d& body_to_map, double roll_rad);

/**
 * d roll / d w for a small rotation w applied on the left in map axes, R -> exp([w]x) R (the
 * attitude-error convention of the INS filter and of the NDT covariance): with the body rate
 * w_b = R^T w, roll_dot = w_bx + sin(roll) tan(pitch) w_by + cos(roll) tan(pitch) w_bz.
 * Singular at pitch = +-90 deg (never reached by a road vehicle).
 */
Eigen::RowVector3d rollJacobianMapError(const Eigen::Matrix3d& body_to_map);

/** The small rotation w (map axes, rad) with exp([w]x) from = to: log(to from^T). */
Eigen::Vector3d rotationDifferenceMap(const Eigen::Matrix3d& to, const Eigen::Matrix3d& from);

}  // namespace ins_ndt_fdie::fdie
