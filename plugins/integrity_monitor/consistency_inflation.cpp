/** @brief ConsistencyInflation: the overbound factor of the recent normalized separations. */
#include "consistency_inflation.h"

#include "protection_levels.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace ins_ndt_fdie::integrity {
namespace {

/** Quantile levels fitted (core to tail) and the samples a level needs above it. */
constexpr double kOverboundLevels[] = {0.5, 0.68, 0.8, 0.9, 0.95, 0.99};
constexpr double kTailSamples = 5.0;

}  // namespace

double overboundFactor(std::vector<double> z) {
  std::sort(z.begin(), z.end());
  const double n = static_cast<double>(z.size());
  double factor = 1.0;
  for (double p : kOverboundLevels) {
    if (n * (1.0 - p) < kTailSamples) break;
    const size_t index = std::min(z.size() - 1, static_cast<size_t>(std::ceil(p * n)) - 1);
    factor = std::max(factor, z[index] / twoSidedGaussianQuantile(1.0 - p));
  }
  return factor;
}

ConsistencyInflation::ConsistencyInflation(const ConsistencyParams& params) : params_(params) {
  if (!(params.window_s > 0.0) || !(params.sample_interval_s > 0.0) || params.min_samples < 1 ||
      !(params.max_factor >= 1.0))
    throw std::invalid_argument(
        "ConsistencyInflation: window_s and sample_interval_s must be > 0, min_samples >= 1, "
        "max_factor >= 1");
}

void ConsistencyInflation::add(Time t, double z) {
  if (!std::isfinite(z) || z < 0.0 || !std::isfinite(t)) return;
  if (!samples_.empty() && t - samples_.back().first < params_.sample_interval_s - 1e-9) return;
  samples_.emplace_back(t, z);
  while (samples_.front().first < t - params_.window_s) samples_.pop_front();
  update();
}

void ConsistencyInflation::update() {
  if (!estimated()) {
    factor_ = 1.0;
    return;
  }
  std::vector<double> z;
  z.reserve(samples_.size());
  for (const auto& sample : samples_) z.push_back(sample.second);
  factor_ = std::min(params_.max_factor, overboundFactor(std::move(z)));
}

}  // namespace ins_ndt_fdie::integrity
