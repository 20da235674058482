/** @brief NoiseScaleEstimator: median-NIS covariance matching by bisection in log scale. */
#include "noise_scale_estimator.h"

#include "chi2.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <vector>

namespace ins_ndt_fdie::ins {

NoiseScaleEstimator::NoiseScaleEstimator(const NoiseScaleParams& params) : params_(params) {}

void NoiseScaleEstimator::reset() {
  window_.clear();
  scale_ = 1.0;
}

void NoiseScaleEstimator::add(const Measurement::Vector& innovation,
                              const Measurement::Noise& predicted_hpht,
                              const Measurement::Noise& reported_r, double gate_probability) {
  if (!innovation.allFinite() || !predicted_hpht.allFinite() || !reported_r.allFinite()) return;
  gate_probability_ = std::clamp(gate_probability, 1e-6, 1.0);
  if (!window_.empty() && window_.front().innovation.size() != innovation.size()) window_.clear();
  window_.push_back({innovation, predicted_hpht, reported_r});
  while (static_cast<int>(window_.size()) > params_.window_epochs) window_.pop_front();
  scale_ = static_cast<int>(window_.size()) < params_.min_epochs ? 1.0 : solve();
}

double NoiseScaleEstimator::scaleIncluding(const Measurement::Vector& innovation,
                                           const Measurement::Noise& predicted_hpht,
                                           const Measurement::Noise& reported_r) const {
  NoiseScaleEstimator with_epoch = *this;
  with_epoch.params_.min_epochs = 1;
  with_epoch.add(innovation, predicted_hpht, reported_r);
  return with_epoch.scale();
}

double NoiseScaleEstimator::medianNis(double s) const {
  std::vector<double> nis;
  nis.reserve(window_.size());
  for (const Epoch& e : window_) {
    const Measurement::Noise covariance = e.hpht + s * e.r;
    Eigen::LLT<Measurement::Noise> llt(covariance);
    // A singular S: treat the epoch as a gross outlier (it cannot lower the median).
    nis.push_back(llt.info() == Eigen::Success ? e.innovation.dot(llt.solve(e.innovation))
                                               : INFINITY);
  }
  const auto middle = nis.begin() + static_cast<long>(nis.size() / 2);
  std::nth_element(nis.begin(), middle, nis.end());
  return *middle;
}

double NoiseScaleEstimator::solve() const {
  // The median of chi² truncated at the gate's quantile p is chi²'s quantile at p / 2.
  const double target =
      chi2Quantile(0.5 * gate_probability_, static_cast<int>(window_.front().innovation.size()));
  if (medianNis(1.0) <= target) return 1.0;  // never more confident than the receiver says
  if (medianNis(params_.max_scale) >= target) return params_.max_scale;
  double low = 0.0, high = std::log(params_.max_scale);  // bracket in log s
  for (int iteration = 0; iteration < 40; ++iteration) {
    const double middle = 0.5 * (low + high);
    (medianNis(std::exp(middle)) > target ? low : high) = middle;
  }
  return std::exp(0.5 * (low + high));
}

}  // namespace ins_ndt_fdie::ins
