/** @brief Error-state EKF propagation, gated Joseph-form update and closed-loop feedback. */
#include "error_state_ekf.h"

#include "chi2.h"

#include <Eigen/Cholesky>

#include <cmath>

namespace ins_ndt_fdie::ins {

const char* toString(UpdateKind kind) {
  switch (kind) {
    case UpdateKind::kGnssPosition:
      return "gnss_position";
    case UpdateKind::kGnssVelocity:
      return "gnss_velocity";
    case UpdateKind::kZupt:
      return "zupt";
    case UpdateKind::kZihr:
      return "zihr";
    case UpdateKind::kNhc:
      return "nhc";
    case UpdateKind::kVehicleSpeed:
      return "vehicle_speed";
    case UpdateKind::kPose:
      return "pose";
    case UpdateKind::kLidarMotion:
      return "lidar_motion";
    case UpdateKind::kGnssHorizontal:
      return "gnss_horizontal";
    case UpdateKind::kGnssVertical:
      return "gnss_vertical";
    default:
      return "unknown";
  }
}

const char* toString(DecisionReason reason) {
  switch (reason) {
    case DecisionReason::kAccepted:
      return "accepted";
    case DecisionReason::kAcceptedUngated:
      return "accepted_ungated";
    case DecisionReason::kRejectedChi2:
      return "rejected_chi2";
    case DecisionReason::kReadmittedAfterLockout:
      return "readmitted_after_lockout";
    case DecisionReason::kRejectedInvalid:
      return "rejected_invalid";
    case DecisionReason::kRejectedNumerical:
      return "rejected_numerical";
    default:
      return "unknown";
  }
}

Measurement::Measurement(UpdateKind k, int dim)
    : kind(k),
      innovation(Vector::Zero(dim)),
      jacobian(Jacobian::Zero(dim, kStateCount)),
      noise_covariance(Noise::Zero(dim, dim)) {}

ErrorStateEkf::ErrorStateEkf(const ProcessNoise& noise, const InnovationGateParams& gate)
    : noise_(noise),
      gate_(gate),
      continuous_noise_(continuousNoiseDiagonal(noise)),
      accumulator_(noise) {
  thresholds_[0] = 0.0;
  for (int dim = 1; dim <= kMaxMeasurementDim; ++dim) {
    thresholds_[dim] = chi2Quantile(gate_.probability, dim);
  }
}

CovarianceMatrix multiplyTransitions(const CovarianceMatrix& later,
                                     const CovarianceMatrix& earlier) {
  // [A1 B1; 0 D1] [A2 B2; 0 D2] = [A1 A2, A1 B2 + B1 D2; 0, D1 D2] with D diagonal.
  constexpr int kNav = StateIndex::kAccelBias;
  constexpr int kSensor = kStateCount - kNav;
  const auto a1 = later.topLeftCorner<kNav, kNav>();
  const auto b1 = later.topRightCorner<kNav, kSensor>();
  const auto a2 = earlier.topLeftCorner<kNav, kNav>();
  const auto b2 = earlier.topRightCorner<kNav, kSensor>();
  const Eigen::Matrix<double, kSensor, 1> d1 = later.diagonal().tail<kSensor>();
  const Eigen::Matrix<double, kSensor, 1> d2 = earlier.diagonal().tail<kSensor>();
  CovarianceMatrix out = CovarianceMatrix::Zero();
  out.topLeftCorner<kNav, kNav>() = a1.lazyProduct(a2);
  out.topRightCorner<kNav, kSensor>() = a1.lazyProduct(b2) + b1 * d2.asDiagonal();
  out.diagonal().tail<kSensor>() = d1.cwiseProduct(d2);
  return out;
}

CovarianceMatrix transitionSandwich(const CovarianceMatrix& phi, const CovarianceMatrix& p) {
  // Phi = [A B; 0 D] with D diagonal: sensor errors only decay, so their rows of F, and of
  // every product of (I + F dt + ...), are diagonal. Blockwise this costs ~6k multiply-adds
  // instead of 2 x N³ for the dense product.
  constexpr int kNav = StateIndex::kAccelBias;  // position, velocity, attitude
  constexpr int kSensor = kStateCount - kNav;
  const auto a = phi.topLeftCorner<kNav, kNav>();
  const auto b = phi.topRightCorner<kNav, kSensor>();
  const Eigen::Matrix<double, kSensor, 1> d = phi.diagonal().tail<kSensor>();
  const auto p11 = p.topLeftCorner<kNav, kNav>();
  const auto p12 = p.topRightCorner<kNav, kSensor>();
  const auto p22 = p.bottomRightCorner<kSensor, kSensor>();
  const Eigen::Matrix<double, kNav, kNav> top_left_left =
      a.lazyProduct(p11) + b.lazyProduct(p12.transpose());
  const Eigen::Matrix<double, kNav, kSensor> top_right = a.lazyProduct(p12) + b.lazyProduct(p22);
  CovarianceMatrix out;
  out.topLeftCorner<kNav, kNav>() =
      top_left_left.lazyProduct(a.transpose()) + top_right.lazyProduct(b.transpose());
  out.topRightCorner<kNav, kSensor>() = top_right * d.asDiagonal();
  out.bottomLeftCorner<kSensor, kNav>() = out.topRightCorner<kNav, kSensor>().transpose();
  out.bottomRightCorner<kSensor, kSensor>() = d.asDiagonal() * p22 * d.asDiagonal();
  return 0.5 * (out + out.transpose());
}

void ErrorStateEkf::setCovariance(const CovarianceMatrix& covariance) {
  covariance_ = 0.5 * (covariance + covariance.transpose());
  clones_.clear();  // their correlation with the replaced covariance is unknown
}

void ErrorStateEkf::accumulateStep(const InsState& state, const StrapdownStepInfo& step) {
  accumulator_.addStep(state, step);
}

CovarianceMatrix ErrorStateEkf::propagateCovariance() {
  const CovarianceMatrix phi = accumulator_.phi();
  const double duration_s = accumulator_.durationSeconds();
  accumulator_.reset();
  if (!(duration_s > 0.0)) return CovarianceMatrix::Identity();
  // Trapezoidal discrete noise: Qd ~ (Phi Qc Phi^T + Qc) T / 2, folded into one product.
  const ErrorVector half_q = 0.5 * duration_s * continuous_noise_;
  CovarianceMatrix p_plus_q = covariance_;
  p_plus_q.diagonal() += half_q;
  covariance_ = transitionSandwich(phi, p_plus_q);
  covariance_.diagonal() += half_q;
  clones_.propagate(phi);
  return phi;
}

void ErrorStateEkf::setGnssErrorVariance(const Eigen::Vector3d& variance_ned_m2) {
  noise_.gnss_error_variance_ned_m2 = variance_ned_m2;
  continuous_noise_.segment<3>(StateIndex::kGnssError) = gnssErrorNoiseDensity(noise_);
}

void ErrorStateEkf::addNavigationNoise(const Eigen::Matrix<double, 9, 1>& variance) {
  covariance_.diagonal().head<9>() += variance.cwiseMax(0.0);
}

DecisionReason ErrorStateEkf::gateDecision(UpdateKind kind, Time t, bool gated, double lambda,
                                           double threshold, double predicted_trace,
                                           double& r_inflation, bool& inflate_covariance,
                                           const Measurement* rejected,
                                           const Measurement::Noise* s) {
  LockoutState& lock = lockout_[static_cast<int>(kind)];
  r_inflation = 1.0;
  inflate_covariance = false;
  if (!gated) return DecisionReason::kAcceptedUngated;
  // A run of rejections counts while the measurements keep coming: after a gap (an outage)
  // the prediction has moved, and the rejections before it say nothing about it.
  if (t - lock.last_gated_t > gate_.lockout_max_gap_s) lock.consecutive_rejections = 0;
  lock.last_gated_t = t;
  if (lambda <= threshold) {
    lock.consecutive_rejections = 0;
    lock.reference_trace = predicted_trace;
    lock.run.clear();
    return DecisionReason::kAccepted;
  }
  if (lock.consecutive_rejections++ == 0) {
    lock.first_rejection_t = t;
    lock.first_rejection_trace = predicted_trace;
    lock.run.clear();
  }
  constexpr size_t kMaxRunEpochs = 5000;
  if (gate_.lockout_consensus_s > 0.0 && rejected && s && lock.run.size() < kMaxRunEpochs)
    lock.run.emplace_back(rejected->innovation, *s);
  if (lock.consecutive_rejections >= gate_.lockout_rejection_count &&
      rejectionsAgree(lock, t, threshold)) {
    inflate_covariance = true;
    return DecisionReason::kReadmittedAfterLockout;
  }
  if (std::isnan(lock.reference_trace)) lock.reference_trace = predicted_trace;
  // Growth against the last gate pass, not the first rejection: after an outage the
  // covariance grew before the first rejection, and a persistent outlier (steady covariance)
  // must stay isolated.
  const double growth_limit = gate_.lockout_covariance_growth_ratio * lock.reference_trace;
  const bool locked_out = lock.consecutive_rejections >= gate_.lockout_rejection_count &&
                          t - lock.first_rejection_t >= gate_.lockout_min_duration_s &&
                          predicted_trace >= growth_limit;
  if (!locked_out) return DecisionReason::kRejectedChi2;
  // Re-admit. Inflated R: this innovation sits at about the gate; the pull of a gross outlier
  // stays bounded (K ~ P / (lambda R)) while a drifted INS is reconciled over the following
  // re-admissions (the count is kept: every further rejection is re-admitted while the
  // covariance stays above the ratio).
  const std::string& mode = gate_.lockout_readmission;
  inflate_covariance = mode == "inflate_covariance" ||
                       (mode == "by_cause" && lock.first_rejection_trace >= growth_limit);
  if (!inflate_covariance)
    r_inflation = std::max(gate_.lockout_min_r_inflation, lambda / threshold);
  return DecisionReason::kReadmittedAfterLockout;
}

bool ErrorStateEkf::rejectionsAgree(const LockoutState& lock, Time t, double threshold) const {
  if (!(gate_.lockout_consensus_s > 0.0) ||
      t - lock.first_rejection_t < gate_.lockout_consensus_s || lock.run.size() < 2)
    return false;
  Measurement::Vector mean = Measurement::Vector::Zero(lock.run.front().first.size());
  for (const auto& [innovation, s] : lock.run) {
    if (innovation.size() != mean.size()) return false;
    mean += innovation;
  }
  mean /= static_cast<double>(lock.run.size());
  double scatter = 0.0;
  for (const auto& [innovation, s] : lock.run) {
    Eigen::LLT<Measurement::Noise> llt(s);
    if (llt.info() != Eigen::Success) return false;
    const Measurement::Vector d = innovation - mean;
    scatter += d.dot(llt.solve(d));
  }
  return scatter / static_cast<double>(lock.run.size()) <= threshold;
}

UpdateDecision ErrorStateEkf::update(const Measurement& m, Time t, bool gated, InsState& state) {
  UpdateDecision decision;
  decision.t = t;
  decision.kind = m.kind;
  decision.dim = m.dim();
  decision.threshold = thresholds_[decision.dim];
  if (!m.innovation.allFinite() || !m.jacobian.allFinite() || !m.noise_covariance.allFinite()) {
    decision.reason = DecisionReason::kRejectedInvalid;
    decision.lambda = std::numeric_limits<double>::quiet_NaN();
    return decision;
  }
  // Small products: coefficient-based (lazyProduct) beats Eigen's blocked GEMM here.
  Eigen::Matrix<double, Eigen::Dynamic, kStateCount, 0, kMaxMeasurementDim, kStateCount> hp =
      m.jacobian.lazyProduct(covariance_);
  Measurement::Noise hpht = hp.lazyProduct(m.jacobian.transpose());
  Measurement::Noise s = hpht + m.noise_covariance;
  Eigen::LLT<Measurement::Noise> llt(s);
  if (llt.info() != Eigen::Success) {
    decision.reason = DecisionReason::kRejectedNumerical;
    return decision;
  }
  decision.lambda = m.innovation.dot(llt.solve(m.innovation));
  bool inflate_covariance = false;
  decision.reason = gateDecision(m.kind, t, gated, decision.lambda, decision.threshold,
                                 hpht.trace(), decision.r_inflation, inflate_covariance, &m, &s);
  if (decision.reason == DecisionReason::kRejectedChi2) return decision;
  if (decision.reason == DecisionReason::kReadmittedAfterLockout && inflate_covariance) {
    decision.covariance_inflation = gateCovarianceInflation(m, decision.threshold);
    inflateNavigationCovariance(decision.covariance_inflation);
    hp = m.jacobian.lazyProduct(covariance_);
    hpht = hp.lazyProduct(m.jacobian.transpose());
  }
  if (decision.r_inflation != 1.0 || decision.covariance_inflation != 1.0) {
    s = hpht + decision.r_inflation * m.noise_covariance;
    llt.compute(s);
    if (llt.info() != Eigen::Success) {
      decision.reason = DecisionReason::kRejectedNumerical;
      return decision;
    }
  }
  decision.accepted = true;

  // K = P H^T S^-1 = (S^-1 H P)^T.
  const Eigen::Matrix<double, kStateCount, Eigen::Dynamic, 0, kStateCount, kMaxMeasurementDim>
      gain = llt.solve(hp).transpose();
  const ErrorVector correction = gain.lazyProduct(m.innovation);
  // Joseph form P+ = (I - KH) P (I - KH)^T + K R K^T, valid for any gain (also the inflated
  // re-admission), evaluated expanded as P - K(HP) - (K(HP))^T + K S K^T: O(n² m) instead of
  // two dense n³ products, symmetric by construction.
  clones_.correctForStateUpdate(m.jacobian, hp, llt, m.innovation);  // uses P before the update
  const CovarianceMatrix khp = gain.lazyProduct(hp);
  const Eigen::Matrix<double, kStateCount, Eigen::Dynamic, 0, kStateCount, kMaxMeasurementDim>
      gain_s = gain.lazyProduct(s);
  CovarianceMatrix updated = covariance_ - khp - khp.transpose();
  updated += gain_s.lazyProduct(gain.transpose());
  covariance_ = 0.5 * (updated + updated.transpose());
  injectErrorState(correction, state);
  return decision;
}

void ErrorStateEkf::inflateNavigationCovariance(double factor) {
  constexpr int kNav = StateIndex::kAccelBias;
  const double root = std::sqrt(factor);
  covariance_.topLeftCorner<kNav, kNav>() *= factor;
  covariance_.topRightCorner<kNav, kStateCount - kNav>() *= root;
  covariance_.bottomLeftCorner<kStateCount - kNav, kNav>() *= root;
  clones_.scaleNavigationColumns(kNav, root);
}

UpdateDecision ErrorStateEkf::updateClones(UpdateKind kind, const Eigen::VectorXd& innovation,
                                           const Eigen::MatrixXd& jacobian,
                                           const Eigen::MatrixXd& noise, Time t, bool gated,
                                           InsState& state) {
  UpdateDecision decision;
  decision.t = t;
  decision.kind = kind;
  decision.dim = static_cast<int>(innovation.size());
  decision.threshold = thresholds_.at(decision.dim);
  if (!innovation.allFinite() || !jacobian.allFinite() || !noise.allFinite() ||
      jacobian.cols() != static_cast<Eigen::Index>(kCloneDim * clones_.size())) {
    decision.reason = DecisionReason::kRejectedInvalid;
    decision.lambda = std::numeric_limits<double>::quiet_NaN();
    return decision;
  }
  PoseClones::CloneUpdate prepared = clones_.prepare(jacobian, noise);
  Eigen::LLT<Eigen::MatrixXd> llt(prepared.s);
  if (llt.info() != Eigen::Success) {
    decision.reason = DecisionReason::kRejectedNumerical;
    return decision;
  }
  decision.lambda = innovation.dot(llt.solve(innovation));
  // The lock-out guard of update(), re-admitting with an inflated R only (a bounded pull): an
  // inflated navigation covariance would leave the clones' covariance inconsistent with it.
  bool inflate_covariance = false;
  decision.reason =
      gateDecision(kind, t, gated, decision.lambda, decision.threshold,
                   (prepared.s - noise).trace(), decision.r_inflation, inflate_covariance);
  if (decision.reason == DecisionReason::kRejectedChi2) return decision;
  if (decision.r_inflation != 1.0 || inflate_covariance) {
    decision.r_inflation = std::max(decision.r_inflation, decision.lambda / decision.threshold);
    prepared = clones_.prepare(jacobian, decision.r_inflation * noise);
    llt.compute(prepared.s);
    if (llt.info() != Eigen::Success) {
      decision.reason = DecisionReason::kRejectedNumerical;
      return decision;
    }
  }
  decision.accepted = true;
  Eigen::VectorXd correction;
  const Eigen::MatrixXd state_gain = clones_.applyUpdate(prepared, llt, innovation, correction);
  CovarianceMatrix updated = covariance_ - state_gain * prepared.h_cross;
  covariance_ = 0.5 * (updated + updated.transpose());
  injectErrorState(ErrorVector(correction), state);
  return decision;
}

double ErrorStateEkf::gateCovarianceInflation(const Measurement& m, double threshold) const {
  constexpr int kNav = StateIndex::kAccelBias;
  const auto lambda_with = [&](double factor) {
    CovarianceMatrix p = covariance_;
    const double root = std::sqrt(factor);
    p.topLeftCorner<kNav, kNav>() *= factor;
    p.topRightCorner<kNav, kStateCount - kNav>() *= root;
    p.bottomLeftCorner<kStateCount - kNav, kNav>() *= root;
    const Measurement::Noise s =
        m.jacobian.lazyProduct(p).lazyProduct(m.jacobian.transpose()) + m.noise_covariance;
    Eigen::LLT<Measurement::Noise> llt(s);
    return llt.info() == Eigen::Success ? m.innovation.dot(llt.solve(m.innovation)) : 0.0;
  };
  constexpr double kMaxFactor = 1e8;
  if (lambda_with(1.0) <= threshold) return 1.0;
  if (lambda_with(kMaxFactor) > threshold) return kMaxFactor;
  double low = 0.0, high = std::log(kMaxFactor);  // lambda decreases in the factor
  for (int iteration = 0; iteration < 40; ++iteration) {
    const double middle = 0.5 * (low + high);
    (lambda_with(std::exp(middle)) > threshold ? low : high) = middle;
  }
  return std::exp(high);
}

bool ErrorStateEkf::covarianceLooksSane() const {
  return covariance_.allFinite() && (covariance_.diagonal().array() >= 0.0).all();
}

bool ErrorStateEkf::covarianceHealthy() const {
  if (!covariance_.allFinite()) return false;
  if ((covariance_.diagonal().array() < 0.0).any()) return false;
  // Zero-variance states (e.g. a fixed speed scale) are allowed: test the positive block.
  CovarianceMatrix regularized = covariance_;
  regularized.diagonal().array() += 1e-18;
  Eigen::LLT<CovarianceMatrix> llt(regularized);
  return llt.info() == Eigen::Success;
}

void ErrorStateEkf::resetGate() { lockout_.fill(LockoutState{}); }

}  // namespace ins_ndt_fdie::ins
