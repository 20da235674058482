/** @brief Error-state RTS smoother: forward-pass store and backward recursion. */
#include "rts_smoother.h"

#include "error_state_ekf.h"

#include <Eigen/Cholesky>

#include <algorithm>

namespace ins_ndt_fdie::ins {

PackedCovariance packCovariance(const CovarianceMatrix& covariance) {
  PackedCovariance packed;
  int n = 0;
  for (int row = 0; row < kStateCount; ++row) {
    for (int col = row; col < kStateCount; ++col) packed(n++) = covariance(row, col);
  }
  return packed;
}

CovarianceMatrix unpackCovariance(const PackedCovariance& packed) {
  CovarianceMatrix covariance;
  int n = 0;
  for (int row = 0; row < kStateCount; ++row) {
    for (int col = row; col < kStateCount; ++col) {
      covariance(row, col) = covariance(col, row) = packed(n++);
    }
  }
  return covariance;
}

void ForwardPassStore::startSegment(const InsState& state, const CovarianceMatrix& covariance) {
  ForwardEpoch epoch;
  epoch.t = state.t;
  epoch.starts_segment = true;
  epoch.predicted = epoch.updated = state;
  epoch.predicted_covariance = epoch.updated_covariance = packCovariance(covariance);
  epoch.transition.setIdentity();
  epochs_.push_back(epoch);
  chain_.setIdentity();
  has_segment_ = true;
}

void ForwardPassStore::addPropagation(const CovarianceMatrix& phi) {
  if (!has_segment_) return;
  chain_ = multiplyTransitions(phi, chain_);
}

void ForwardPassStore::beforeUpdate(const InsState& state, const CovarianceMatrix& covariance) {
  if (!has_segment_) return;
  const bool epoch_open = !epochs_.empty() && epochs_.back().t == state.t && chain_.isIdentity(0.0);
  if (epoch_open) return;
  ForwardEpoch epoch;
  epoch.t = state.t;
  epoch.predicted = epoch.updated = state;
  epoch.predicted_covariance = epoch.updated_covariance = packCovariance(covariance);
  epoch.transition = chain_;
  epochs_.push_back(epoch);
  chain_.setIdentity();
}

void ForwardPassStore::afterUpdate(const InsState& state, const CovarianceMatrix& covariance) {
  if (!has_segment_ || epochs_.empty()) return;
  epochs_.back().updated = state;
  epochs_.back().updated_covariance = packCovariance(covariance);
}

void ForwardPassStore::clear() {
  epochs_.clear();
  chain_.setIdentity();
  has_segment_ = false;
}

std::vector<SmoothedEpoch> smoothRts(const std::vector<ForwardEpoch>& epochs) {
  std::vector<SmoothedEpoch> out(epochs.size());
  for (int k = static_cast<int>(epochs.size()) - 1; k >= 0; --k) {
    const ForwardEpoch& fwd = epochs[k];
    SmoothedEpoch& s = out[k];
    s.t = fwd.t;
    s.starts_segment = fwd.starts_segment;
    const bool last_of_segment =
        k + 1 == static_cast<int>(epochs.size()) || epochs[k + 1].starts_segment;
    const CovarianceMatrix p_updated = unpackCovariance(fwd.updated_covariance);
    if (last_of_segment) {
      s.state = fwd.updated;
      s.covariance = p_updated;
      s.correction_from_updated.setZero();
    } else {
      const ForwardEpoch& next_fwd = epochs[k + 1];
      const SmoothedEpoch& next = out[k + 1];
      const CovarianceMatrix p_next_predicted = unpackCovariance(next_fwd.predicted_covariance);
      // A^T = (P-_{k+1})^-1 Phi P+_k, solved with a Cholesky factorization (P- is SPD).
      const Eigen::LDLT<CovarianceMatrix> ldlt(p_next_predicted);
      const CovarianceMatrix gain = ldlt.solve(next_fwd.transition * p_updated).transpose();
      s.correction_from_updated = gain * next.correction_from_predicted;
      s.state = fwd.updated;
      injectErrorState(s.correction_from_updated, s.state);
      s.covariance = p_updated + gain * (next.covariance - p_next_predicted) * gain.transpose();
      s.covariance = 0.5 * (s.covariance + s.covariance.transpose());
    }
    s.correction_from_predicted = errorStateBetween(fwd.predicted, s.state);
  }
  return out;
}

InsState smoothedStateAt(const std::vector<SmoothedEpoch>& smoothed, const InsState& forward) {
  const auto after =
      std::upper_bound(smoothed.begin(), smoothed.end(), forward.t,
                       [](Time t, const SmoothedEpoch& epoch) { return t < epoch.t; });
  if (after == smoothed.begin() || after == smoothed.end() || after->starts_segment) {
    if (after != smoothed.begin() && (after - 1)->t == forward.t) return (after - 1)->state;
    return forward;
  }
  const SmoothedEpoch& a = *(after - 1);
  const SmoothedEpoch& b = *after;
  const double w = (forward.t - a.t) / (b.t - a.t);
  const ErrorVector correction =
      (1.0 - w) * a.correction_from_updated + w * b.correction_from_predicted;
  InsState out = forward;
  injectErrorState(correction, out);
  return out;
}

}  // namespace ins_ndt_fdie::ins
