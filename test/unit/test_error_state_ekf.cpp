/** @brief Unit tests of the error-state EKF: transition matrix, measurement Jacobians, Joseph
 * update. */
#include "ins_filter_test_support.h"

#include <error_dynamics.h>
#include <error_state_ekf.h>
#include <frame_boundary.h>
#include <ins_ndt_fdie/earth_model.h>
#include <measurement_models.h>
#include <strapdown.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace ins_ndt_fdie {
namespace {

using namespace ins_ndt_fdie::ins_test;
using ins::CovarianceMatrix;
using ins::ErrorVector;
using ins::kStateCount;
using ins::StateIndex;

ins::ImuRatesFrd genericRawRates() {
  ins::ImuRatesFrd raw;
  raw.t = 100.0;
  raw.specific_force_frd_mps2 = Eigen::Vector3d(0.8, -0.4, -9.7);
  raw.angular_rate_frd_radps = Eigen::Vector3d(0.05, -0.02, 0.3);
  return raw;
}

/** Scale of the perturbation of each error-state element for numeric differentiation. */
double perturbationScale(int index) {
  if (index < StateIndex::kVelocity) return 1e-2;
  if (index < StateIndex::kAttitude) return 1e-3;
  if (index < StateIndex::kAccelBias) return 1e-6;
  if (index < StateIndex::kGyroBias) return 1e-4;
  if (index < StateIndex::kAccelScale) return 1e-6;
  return 1e-5;
}

/** H = d nu(x (+) dx) / d dx * (-1), by central differences. */
Eigen::MatrixXd numericJacobian(const InsState& x,
                                const std::function<ins::Measurement(const InsState&)>& model) {
  const int dim = model(x).dim();
  Eigen::MatrixXd h(dim, kStateCount);
  for (int j = 0; j < kStateCount; ++j) {
    const double eps = perturbationScale(j);
    ErrorVector dx = ErrorVector::Zero();
    dx(j) = eps;
    InsState plus = x, minus = x;
    ins::injectErrorState(dx, plus);
    ins::injectErrorState(-dx, minus);
    Eigen::VectorXd nu_plus = model(plus).innovation, nu_minus = model(minus).innovation;
    h.col(j) = -(nu_plus - nu_minus) / (2.0 * eps);
  }
  return h;
}

void expectJacobianMatchesNumeric(const std::function<ins::Measurement(const InsState&)>& model) {
  const InsState x = genericState();
  const ins::Measurement m = model(x);
  const Eigen::MatrixXd numeric = numericJacobian(x, model);
  const Eigen::MatrixXd analytic = m.jacobian;
  ASSERT_EQ(numeric.rows(), analytic.rows());
  const double scale = std::max(1.0, analytic.cwiseAbs().maxCoeff());
  for (int r = 0; r < analytic.rows(); ++r) {
    for (int c = 0; c < kStateCount; ++c) {
      EXPECT_NEAR(analytic(r, c), numeric(r, c), 2e-5 * scale + 2e-3 * std::abs(numeric(r, c)))
          << ins::toString(m.kind) << " row " << r << " col " << c;
    }
  }
}

ins::VehicleMounting genericMounting() {
  ins::VehicleMounting mounting;
  mounting.c_vehicle_from_imu = ins::vehicleFromImuFrd({1.0, -0.5, 2.0});
  mounting.lever_arm_imu_to_constraint_point_frd_m = Eigen::Vector3d(-1.5, 0.2, 0.4);
  return mounting;
}

// Error-state EKF: transition matrix and measurement Jacobians vs numeric differentiation

TEST(ErrorStateEkfTest, TransitionMatrixMatchesNumericPropagation) {
  // As the filter does it: S accumulated over 5 IMU steps, Phi = I + S + S²/2 per interval,
  // intervals chained; compared with propagating perturbed nominal states for 1 s.
  const InsState start = genericState();
  ins::ProcessNoise noise;
  ins::TransitionAccumulator accumulator(noise);
  CovarianceMatrix phi = CovarianceMatrix::Identity();
  ins::ImuRatesFrd raw0 = genericRawRates(), raw1 = raw0;
  const double dt = 0.01;
  const int steps = 100;
  auto propagate = [&](InsState s, bool accumulate) {
    for (int k = 0; k < steps; ++k) {
      raw0.t = start.t + k * dt;
      raw1.t = raw0.t + dt;
      const ins::ImuStep step =
          ins::compensateImuStep(ins::linearImuStep(raw0, raw1), s.imu_errors);
      const ins::StrapdownStepInfo info = ins::strapdownStep(step, s);
      if (!accumulate) continue;
      accumulator.addStep(s, info);
      if (accumulator.stepCount() == 5) {
        phi = ins::multiplyTransitions(accumulator.phi(), phi);
        accumulator.reset();
      }
    }
    return s;
  };
  const InsState nominal_end = propagate(start, true);
  for (int j = 0; j < kStateCount - 1; ++j) {
    const double eps = perturbationScale(j) * 10.0;
    ErrorVector dx = ErrorVector::Zero();
    dx(j) = eps;
    InsState plus = start, minus = start;
    ins::injectErrorState(dx, plus);
    ins::injectErrorState(-dx, minus);
    const ErrorVector column = (ins::errorStateBetween(nominal_end, propagate(plus, false)) -
                                ins::errorStateBetween(nominal_end, propagate(minus, false))) /
                               (2.0 * eps);
    const double norm = std::max(1e-3, column.norm());
    EXPECT_LT((phi.col(j) - column).norm(), 1e-2 * norm)
        << "column " << j << "\nphi " << phi.col(j).transpose() << "\nnum " << column.transpose();
  }
}

/** A measurement model at the state it is evaluated at, by name. */
struct NamedModel {
  std::string name;
  std::function<ins::Measurement(const InsState&)> model;
};

/** The rates of a vehicle at rest: the Earth's rate in the body frame of the generic state. */
ins::ImuRatesFrd earthRateAtRest() {
  ins::ImuRatesFrd rates = genericRawRates();
  const InsState x = genericState();
  rates.angular_rate_frd_radps =
      x.q_ned_from_frd.conjugate() * ins::earthRateNed_radps(x.latitude_rad);
  return rates;
}

std::vector<NamedModel> measurementModels() {
  const ins::GeodeticRad fix{37.00001 * kDegToRad, -121.99999 * kDegToRad, 44.0};
  const ins::GeodeticRad position{37.000002 * kDegToRad, -122.000001 * kDegToRad, 45.3};
  const Eigen::Quaterniond q =
      ins::quaternionFromRotationVector(Eigen::Vector3d(1e-3, -2e-3, 5e-4)) *
      genericState().q_ned_from_frd;
  const ins::VehicleMounting mounting = genericMounting();
  const Eigen::Vector3d lever_arm(0.5, -0.3, -1.2);
  return {
      {"GnssPosition",
       [=](const InsState& x) {
         return ins::gnssPositionMeasurement(x, fix, Eigen::Matrix3d::Identity(), lever_arm);
       }},
      {"GnssVelocity",
       [=](const InsState& x) {
         return ins::gnssVelocityMeasurement(x, Eigen::Vector3d(10.1, -2.9, 0.1),
                                             Eigen::Matrix3d::Identity(), lever_arm,
                                             genericRawRates());
       }},
      {"Zupt", [](const InsState& x) { return ins::zuptMeasurement(x, 0.02); }},
      // A generic rate (turning, scaled) exercises every column; at rest the mean rate is the
      // Earth's.
      {"ZihrTurning",
       [](const InsState& x) { return ins::zihrMeasurement(x, genericRawRates(), 1e-8); }},
      {"ZihrAtRest",
       [](const InsState& x) { return ins::zihrMeasurement(x, earthRateAtRest(), 1e-8); }},
      {"NhcWithBoresightAndLeverArm",
       [=](const InsState& x) {
         return ins::nhcMeasurement(x, mounting, genericRawRates(), 0.1, 0.1);
       }},
      {"VehicleSpeedWithScaleFactor",
       [=](const InsState& x) {
         return ins::vehicleSpeedMeasurement(x, mounting, genericRawRates(), 10.5, 0.01);
       }},
      {"Pose",
       [=](const InsState& x) {
         return ins::poseMeasurement(x, position, q, Eigen::Matrix<double, 6, 6>::Identity());
       }},
  };
}

class MeasurementJacobianTest : public ::testing::TestWithParam<NamedModel> {};

TEST_P(MeasurementJacobianTest, MatchesNumericDifferentiation) {
  expectJacobianMatchesNumeric(GetParam().model);
}

INSTANTIATE_TEST_SUITE_P(ErrorStateEkf, MeasurementJacobianTest,
                         ::testing::ValuesIn(measurementModels()),
                         [](const ::testing::TestParamInfo<NamedModel>& info) {
                           return info.param.name;
                         });

TEST(ErrorStateEkfTest, JosephUpdateKeepsCovarianceSymmetricPositiveDefinite) {
  ins::ErrorStateEkf ekf(ins::ProcessNoise{}, ins::InnovationGateParams{});
  CovarianceMatrix p = CovarianceMatrix::Identity();
  p.diagonal().segment<3>(StateIndex::kGyroBias).setConstant(1e-10);
  ekf.setCovariance(p);
  InsState state = genericState();
  for (int i = 0; i < 50; ++i) {
    const ins::Measurement m = ins::gnssPositionMeasurement(
        state, {state.latitude_rad, state.longitude_rad, state.height_m},
        Eigen::Matrix3d::Identity() * 1e-6, Eigen::Vector3d(0.5, -0.3, -1.2));
    ekf.update(m, 100.0, false, state);
  }
  EXPECT_TRUE(ekf.covarianceHealthy());
  EXPECT_LT((ekf.covariance() - ekf.covariance().transpose()).cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace ins_ndt_fdie
