/** @brief Sliding-window stationarity detector (running sums, periodically recomputed). */
#include "stationarity_detector.h"

#include <cmath>

namespace ins_ndt_fdie::ins {
namespace {

Eigen::Matrix<double, 6, 1> stacked(const ImuRatesFrd& r) {
  Eigen::Matrix<double, 6, 1> x;
  x << r.specific_force_frd_mps2, r.angular_rate_frd_radps;
  return x;
}

}  // namespace

void StationarityDetector::addImu(const ImuRatesFrd& raw) {
  window_.push_back(raw);
  const Eigen::Matrix<double, 6, 1> x = stacked(raw);
  sum_ += x;
  sum_squares_ += x.cwiseProduct(x);
  while (window_.size() > 2 && window_.back().t - window_[1].t >= params_.window_s) {
    const Eigen::Matrix<double, 6, 1> old = stacked(window_.front());
    sum_ -= old;
    sum_squares_ -= old.cwiseProduct(old);
    window_.pop_front();
    // Running sums drift by rounding over hours: rebuild them now and then.
    if (++pops_since_recompute_ >= 10000) recomputeSums();
  }
}

void StationarityDetector::recomputeSums() {
  sum_.setZero();
  sum_squares_.setZero();
  for (const ImuRatesFrd& r : window_) {
    const Eigen::Matrix<double, 6, 1> x = stacked(r);
    sum_ += x;
    sum_squares_ += x.cwiseProduct(x);
  }
  pops_since_recompute_ = 0;
}

void StationarityDetector::addVehicleSpeed(Time t, double speed_mps) {
  last_speed_t_ = t;
  last_speed_mps_ = speed_mps;
}

void StationarityDetector::addGnssSpeed(Time t, double speed_mps) {
  last_gnss_speed_t_ = t;
  last_gnss_speed_mps_ = speed_mps;
}

void StationarityDetector::reset() {
  window_.clear();
  recomputeSums();
  last_speed_t_ = last_gnss_speed_t_ = -1e300;
}

bool StationarityDetector::windowFull() const {
  return window_.size() >= 3 && window_.back().t - window_.front().t >= 0.9 * params_.window_s;
}

bool StationarityDetector::usesVehicleSpeed(Time t) const {
  return t - last_speed_t_ <= params_.speed_timeout_s;
}

bool StationarityDetector::imuDetectorStationary(const Eigen::Vector3d& gyro_bias_frd_radps) const {
  if (!windowFull()) return false;
  const double n = static_cast<double>(window_.size());
  const Eigen::Matrix<double, 6, 1> mean = sum_ / n;
  const Eigen::Matrix<double, 6, 1> variance =
      (sum_squares_ / n - mean.cwiseProduct(mean)).cwiseMax(0.0);
  const double accel_std = std::sqrt(variance.head<3>().sum());
  const double gyro_std = std::sqrt(variance.tail<3>().sum());
  return accel_std <= params_.max_accel_std_mps2 && gyro_std <= params_.max_gyro_std_radps &&
         (mean.tail<3>() - gyro_bias_frd_radps).norm() <= params_.max_gyro_mean_radps;
}

bool StationarityDetector::isStationary(Time t, const Eigen::Vector3d& gyro_bias_frd_radps) const {
  if (usesVehicleSpeed(t)) return std::abs(last_speed_mps_) <= params_.max_speed_mps;
  const bool gnss_says_moving = std::abs(t - last_gnss_speed_t_) <= params_.gnss_speed_timeout_s &&
                                last_gnss_speed_mps_ > params_.max_gnss_speed_mps;
  return !gnss_says_moving && imuDetectorStationary(gyro_bias_frd_radps);
}

Eigen::Vector3d StationarityDetector::meanSpecificForceFrd() const {
  return window_.empty() ? Eigen::Vector3d::Zero()
                         : Eigen::Vector3d(sum_.head<3>() / static_cast<double>(window_.size()));
}

Eigen::Vector3d StationarityDetector::meanAngularRateFrd() const {
  return window_.empty() ? Eigen::Vector3d::Zero()
                         : Eigen::Vector3d(sum_.tail<3>() / static_cast<double>(window_.size()));
}

}  // namespace ins_ndt_fdie::ins
