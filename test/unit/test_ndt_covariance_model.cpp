/** @brief The calibrated NDT pose covariance: known answers, degenerate directions, bad input. */
#include "ndt_covariance_model.h"

#include <ins_ndt_fdie/config.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ins_ndt_fdie {
namespace {

constexpr double kDeg = M_PI / 180.0;

NdtCovarianceParams testParams() {
  NdtCovarianceParams p;
  p.registration_scale = 3.0;
  p.position_floor_m = 0.1;
  p.attitude_floor_deg = 0.1;
  p.position_drift_per_m = 0.002;
  p.attitude_drift_deg_per_m = 0.001;
  p.degenerate_position_std_m = 0.05;
  p.degenerate_attitude_std_deg = 0.5;
  p.degenerate_position_variance_std_m = 5.0;
  p.degenerate_attitude_variance_std_deg = 5.0;
  return p;
}

Matrix6d diagonal(double position_std_m, double attitude_std_rad) {
  Eigen::Matrix<double, 6, 1> v;
  v << Eigen::Vector3d::Constant(position_std_m * position_std_m),
      Eigen::Vector3d::Constant(attitude_std_rad * attitude_std_rad);
  return v.asDiagonal();
}

TEST(NdtCovarianceModel, ScaledRegistrationPlusFloorPlusDriftSinceTheAnchor) {
  // 1 mm and 0.001 deg registration std, 100 m since the window's first scan.
  const auto c = calibratedNdtCovariance(diagonal(0.001, 0.001 * kDeg), 100.0, testParams());
  ASSERT_TRUE(c.valid);
  EXPECT_EQ(c.degenerate_position_directions, 0);
  const double position = 9e-6 + 0.01 + 0.2 * 0.2;  // (3 mm)^2 + (0.1 m)^2 + (0.002 x 100 m)^2
  const double attitude = (9e-6 + 0.01 + 0.01) * kDeg * kDeg;  // same in deg^2
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(c.covariance(i, i), position, 1e-12);
    EXPECT_NEAR(c.covariance(i + 3, i + 3), attitude, 1e-15);
  }
  EXPECT_NEAR(c.covariance(0, 1), 0.0, 1e-15);
  EXPECT_TRUE((c.covariance.topRightCorner<3, 3>().isZero()));
  // At the anchor only the floor remains beside the registration.
  const auto at_anchor = calibratedNdtCovariance(diagonal(0.001, 0.001 * kDeg), 0.0, testParams());
  EXPECT_NEAR(at_anchor.covariance(0, 0), 9e-6 + 0.01, 1e-12);
}

TEST(NdtCovarianceModel, TheVerticalFloorWidensTheUpAxisOnly) {
  NdtCovarianceParams p = testParams();
  p.vertical_floor_m = 0.5;
  p.position_drift_per_m = 0.0;
  const auto c = calibratedNdtCovariance(diagonal(0.001, 0.001 * kDeg), 100.0, p);
  ASSERT_TRUE(c.valid);
  EXPECT_NEAR(c.covariance(0, 0), 9e-6 + 0.01, 1e-12);  // (3 mm)^2 + (0.1 m)^2
  EXPECT_NEAR(c.covariance(1, 1), 9e-6 + 0.01, 1e-12);
  EXPECT_NEAR(c.covariance(2, 2), 9e-6 + 0.01 + 0.25, 1e-12);                  // + (0.5 m)^2
  EXPECT_NEAR(c.covariance(5, 5), (9e-6 + 0.01 + 0.01) * kDeg * kDeg, 1e-15);  // attitude as before
  // Also where nothing was measured.
  const auto unusable = calibratedNdtCovariance(Matrix6d::Zero(), 0.0, p);
  EXPECT_NEAR(unusable.covariance(2, 2) - unusable.covariance(0, 0), 0.25, 1e-9);
}

TEST(NdtCovarianceModel, AWeaklyConstrainedDirectionGetsTheDegenerateVarianceAlongItOnly) {
  // Along-track (here 30 deg from East) registration std 0.1 m: scaled 0.3 m > 0.05 m.
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Matrix6d registration = diagonal(0.001, 0.001 * kDeg);
  registration.topLeftCorner<3, 3>() =
      r * Eigen::Vector3d(0.01, 1e-6, 1e-6).asDiagonal() * r.transpose();
  const auto c = calibratedNdtCovariance(registration, 0.0, testParams());
  ASSERT_TRUE(c.valid);
  EXPECT_EQ(c.degenerate_position_directions, 1);
  EXPECT_EQ(c.degenerate_attitude_directions, 0);
  const Eigen::Vector3d along = r.col(0), across = r.col(1);
  EXPECT_NEAR(along.dot(c.covariance.topLeftCorner<3, 3>() * along), 25.0 + 0.01, 1e-9);
  EXPECT_NEAR(across.dot(c.covariance.topLeftCorner<3, 3>() * across), 9e-6 + 0.01, 1e-9);
}

TEST(NdtCovarianceModel, AnUnusableRegistrationCovarianceIsDegenerateEverywhere) {
  Matrix6d nan = diagonal(0.001, 0.001);
  nan(2, 2) = std::numeric_limits<double>::quiet_NaN();
  Matrix6d indefinite = diagonal(0.001, 0.001);
  indefinite(0, 1) = indefinite(1, 0) = 1.0;
  for (const Matrix6d& bad : {nan, indefinite, Matrix6d(Matrix6d::Zero())}) {
    const auto c = calibratedNdtCovariance(bad, 10.0, testParams());
    EXPECT_FALSE(c.valid);
    EXPECT_EQ(c.degenerate_position_directions, 3);
    EXPECT_TRUE(c.covariance.allFinite());
    EXPECT_NEAR(c.covariance(0, 0), 25.0 + 0.01 + 0.02 * 0.02, 1e-9);
  }
  // A non-finite or negative distance counts as none.
  const auto c = calibratedNdtCovariance(diagonal(0.001, 0.001 * kDeg),
                                         std::numeric_limits<double>::infinity(), testParams());
  EXPECT_NEAR(c.covariance(0, 0), 9e-6 + 0.01, 1e-12);
}

TEST(NdtCovarianceModel, ParamsRejectUnknownKeysAndOutOfRangeValues) {
  using mrpt::containers::yaml;
  const auto p = loadParams<NdtCovarianceParams>(yaml::FromText("position_floor_m: 0.2\n"), "t");
  EXPECT_DOUBLE_EQ(p.position_floor_m, 0.2);
  EXPECT_THROW(loadParams<NdtCovarianceParams>(yaml::FromText("floor_m: 0.2\n"), "t"), ConfigError);
  EXPECT_THROW(loadParams<NdtCovarianceParams>(yaml::FromText("registration_scale: 0\n"), "t"),
               ConfigError);
}

}  // namespace
}  // namespace ins_ndt_fdie
