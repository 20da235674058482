/** @brief Error-state EKF: propagation, chi2 gate with lock-out guard, Joseph update. */
#pragma once

#include "error_dynamics.h"
#include "ins_state.h"

#include <array>
#include <string>
#include <vector>

namespace ins_ndt_fdie::ins {

constexpr int kMaxMeasurementDim = 6;

enum class UpdateKind : int {
  kGnssPosition = 0,
  kGnssVelocity,
  kZupt,
  kZihr,
  kNhc,
  kVehicleSpeed,
  kPose,
  kCount
};
const char* toString(UpdateKind kind);

enum class DecisionReason : int {
  kAccepted = 0,            ///< passed the chi² gate
  kAcceptedUngated,         ///< gate disabled for this kind
  kRejectedChi2,            ///< fault isolated: lambda > threshold, the prediction is kept
  kReadmittedAfterLockout,  ///< persistent rejection while P grew: fused with inflated R
  kRejectedInvalid,         ///< NaN/Inf in the measurement
  kRejectedNumerical,       ///< S not positive definite
};
const char* toString(DecisionReason reason);

/** One linearized measurement: nu = z - h(x), H = dh/d(dx), R. */
struct Measurement {
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxMeasurementDim, 1>;
  using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, kStateCount, Eigen::RowMajor,
                                 kMaxMeasurementDim, kStateCount>;
  using Noise = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxMeasurementDim,
                              kMaxMeasurementDim>;
  UpdateKind kind = UpdateKind::kGnssPosition;
  Vector innovation;
  Jacobian jacobian;
  Noise noise_covariance;

  Measurement(UpdateKind k, int dim);
  int dim() const { return static_cast<int>(innovation.size()); }
};

/** The record of every update decision (paper eq. 9-12). */
struct UpdateDecision {
  Time t = 0.0;
  UpdateKind kind = UpdateKind::kGnssPosition;
  int dim = 0;
  double lambda = 0.0;     ///< nu^T S^-1 nu (with the nominal R)
  double threshold = 0.0;  ///< chi² quantile for dim at the configured probability
  bool accepted = false;
  DecisionReason reason = DecisionReason::kAccepted;
  double r_inflation = 1.0;  ///< > 1 when re-admitted after a lock-out
};

struct InnovationGateParams {
  double probability = 0.99;
  /** Lock-out guard: after this many consecutive rejections of one kind ... */
  int lockout_rejection_count = 5;
  /** ... while trace(H P H^T) grew by this ratio since the first rejection ... */
  double lockout_covariance_growth_ratio = 1.5;
  /** ... fuse with R * max(this, lambda / threshold). */
  double lockout_min_r_inflation = 4.0;
};

/** later * earlier for two transition matrices of that structure (cheap, exact). */
CovarianceMatrix multiplyTransitions(const CovarianceMatrix& later,
                                     const CovarianceMatrix& earlier);

/** Phi P Phi^T exploiting the diagonal sensor-error rows of Phi (exact, not an approximation). */
CovarianceMatrix transitionSandwich(const CovarianceMatrix& phi, const CovarianceMatrix& p);

/**
 * The error-state EKF around a nominal InsState (closed loop: every accepted update is fed
 * back into the nominal state, after which the error estimate is zero again).
 */
class ErrorStateEkf {
 public:
  ErrorStateEkf(const ProcessNoise& noise, const InnovationGateParams& gate);

  void setCovariance(const CovarianceMatrix& covariance);
  const CovarianceMatrix& covariance() const { return covariance_; }

  /** Accumulates one strapdown step into Phi (cheap, every IMU sample). */
  void accumulateStep(const InsState& state, const StrapdownStepInfo& step);
  /** Drops the accumulated Phi (after a re-initialization). */
  void discardPendingSteps() { accumulator_.reset(); }
  bool hasPendingSteps() const { return accumulator_.stepCount() > 0; }
  double pendingDurationSeconds() const { return accumulator_.durationSeconds(); }

  /** P <- Phi (P + Qc T/2) Phi^T + Qc T/2 (trapezoidal Q); returns the Phi used. */
  CovarianceMatrix propagateCovariance();

  /**
   * Gate, update and feedback. `gated` false: no chi² test (decision still recorded with lambda).
   * A rejected update leaves both the state and the covariance unchanged (prediction kept).
   */
  UpdateDecision update(const Measurement& measurement, Time t, bool gated, InsState& state);

  /** False on NaN/Inf anywhere, negative variances or a failed Cholesky factorization. */
  bool covarianceHealthy() const;
  /** The cheap part of covarianceHealthy() (no factorization), for use after every update. */
  bool covarianceLooksSane() const;

  /** Clears the lock-out counters (after a re-initialization). */
  void resetGate();
  double gateThreshold(int dim) const { return thresholds_[dim]; }

 private:
  /** The chi² test and the lock-out guard; sets r_inflation > 1 on a re-admission. */
  DecisionReason gateDecision(UpdateKind kind, bool gated, double lambda, double threshold,
                              double predicted_trace, double& r_inflation);

  struct LockoutState {
    int consecutive_rejections = 0;
    double predicted_trace_at_first_rejection = 0.0;
  };

  ProcessNoise noise_;
  InnovationGateParams gate_;
  ErrorVector continuous_noise_;
  TransitionAccumulator accumulator_;
  CovarianceMatrix covariance_ = CovarianceMatrix::Identity();
  std::array<double, kMaxMeasurementDim + 1> thresholds_{};
  std::array<LockoutState, static_cast<int>(UpdateKind::kCount)> lockout_{};
};

}  // namespace ins_ndt_fdie::ins
