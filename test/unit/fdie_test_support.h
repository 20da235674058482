/** @brief Shared fixtures of the FDIE core tests: poses, covariances and FDI params. */
#pragma once

// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's SelfAdjointEigenSolver.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <fdie_checks.h>
#include <mapping_fdi.h>
#include <odometry_fde.h>

#include <ins_ndt_fdie/config.h>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

namespace ins_ndt_fdie::fdie::fdie_test {

constexpr double kDeg = M_PI / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline Eigen::Matrix3d rotationRpy(double roll_deg, double pitch_deg, double yaw_deg) {
  return (Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

inline Eigen::Isometry3d pose(double x, double y, double z, double roll_deg = 0.0,
                              double pitch_deg = 0.0, double yaw_deg = 0.0) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.linear() = rotationRpy(roll_deg, pitch_deg, yaw_deg);
  return p;
}

/** Prior covariance: position std 0.05 m, attitude std 0.1 deg on every axis. */
inline Matrix6d goodPriorCovariance() {
  Vector6d sd;
  sd << 0.05, 0.05, 0.05, 0.1 * kDeg, 0.1 * kDeg, 0.1 * kDeg;
  return sd.cwiseAbs2().asDiagonal();
}

inline MappingFdiParams testFdiParams() {
  MappingFdiParams p;
  p.max_height_change_m = 0.3;
  p.max_roll_change_deg = 1.0;
  p.average_window_scans = 4;
  p.height_compensation_m = 0.05;
  p.roll_compensation_deg = 0.1;
  p.max_prior_height_std_m = 0.5;
  p.max_prior_roll_std_deg = 1.0;
  p.history_timeout_s = 2.0;
  return p;
}

inline MappingFdiInput fdiInput(double t, const Eigen::Isometry3d& ndt,
                                const Eigen::Isometry3d& prior) {
  MappingFdiInput in;
  in.t = t;
  in.ndt_body_in_map = ndt;
  in.prior_body_in_map = prior;
  in.prior_covariance = goodPriorCovariance();
  return in;
}

/** Accepted heights 9.0 (dropped by the window of 4), 10.0, 10.1, 10.2, 10.3 at t = 0..0.4 s,
 *  rolls 5 (dropped), 0, 0.2, 0.4, 0.6 deg; average 10.15 m and 0.3 deg, last 10.3 m, 0.6 deg. */
inline MappingFdi fdiWithHistory() {
  MappingFdi fdi(testFdiParams());
  const double heights[] = {9.0, 10.0, 10.1, 10.2, 10.3};
  const double rolls[] = {5.0, 0.0, 0.2, 0.4, 0.6};
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(fdi.commit(0.1 * i, pose(i, 0.0, heights[i], rolls[i])));
  EXPECT_EQ(fdi.historySize(), 4u);
  return fdi;
}

}  // namespace ins_ndt_fdie::fdie::fdie_test
