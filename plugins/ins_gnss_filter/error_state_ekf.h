/** @brief Error-state EKF: propagation, chi2 gate with lock-out guard, Joseph update. */
#pragma once

#include "error_dynamics.h"
#include "ins_state.h"
#include "pose_clones.h"

#include <array>
#include <limits>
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
  kGnssHorizontal,  ///< north, east rows of a fix (gnss_position_test: horizontal_vertical)
  kGnssVertical,    ///< down row of a fix
  kLidarMotion,     ///< relative pose between two cloned poses (LiDAR registration)
  kCount
};
const char* toString(UpdateKind kind);

enum class DecisionReason : int {
  kAccepted = 0,            ///< passed the chi² gate
  kAcceptedUngated,         ///< gate disabled for this kind
  kRejectedChi2,            ///< fault isolated: lambda > threshold, the prediction is kept
  kReadmittedAfterLockout,  ///< persistent rejection while P grew: fused, P or R inflated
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
  double r_inflation = 1.0;           ///< > 1 when re-admitted after a lock-out
  double noise_scale = 1.0;           ///< adaptive scale of the reported R (already in lambda)
  double covariance_inflation = 1.0;  ///< > 1: navigation covariance inflated on re-admission
};

struct InnovationGateParams {
  double probability = 0.99;
  /** Lock-out guard: after this many consecutive rejections of one kind ... */
  int lockout_rejection_count = 5;
  /** ... that have lasted at least this long (a canyon's NLOS fixes come in bursts of a few
   *  tenths of a second to seconds: re-admitting the first of them would adopt it) ... */
  double lockout_min_duration_s = 3.0;
  /** [s] ... with no gap between two of them longer than this (after an outage the prediction
   *  has moved: the run restarts) ... */
  double lockout_max_gap_s = 2.0;
  /** ... while trace(H P H^T) is this ratio above its value at the last update of that kind
   *  that passed the gate (or at the first rejection if none did): the prediction, not the
   *  measurements, has become the doubtful part (it grew during an outage, or while every
   *  measurement was rejected) ... */
  double lockout_covariance_growth_ratio = 1.5;
  /** ... and fuse it, and every further rejected one until one passes the gate again or the
   *  covariance has shrunk below the ratio, either ("inflate_covariance") with the position,
   *  velocity and attitude covariance scaled so that the innovation sits at the gate (the
   *  prediction gives way), or ("inflate_noise") with R * max(lockout_min_r_inflation,
   *  lambda / threshold) (a bounded pull), or ("by_cause") by what the run of rejections says:
   *  if the covariance had already grown past the ratio when the run began, it grew while no
   *  measurement of the kind came (an outage) and the drifted prediction is the doubtful part:
   *  inflate the covariance. If it grew only during the run, the measurements kept arriving and
   *  kept disagreeing (a frozen multipath error at a stop, an NLOS street): a bounded pull.
   *  by_cause assumes the prediction cannot drift past the gate within a run of rejections,
   *  true for a tactical INS (UrbanNav bench, simulator), not for a consumer INS without NHC
   *  in a turn (unit test NhcAndVehicleSpeedBoundTheOutageDrift, INS only: its velocity fixes
   *  are rejected as the heading drifts; with by_cause the outage error grows from 12.8 to
   *  22.5 m). Hence the default inflate_covariance; the tactical pipelines use by_cause. */
  std::string lockout_readmission = "inflate_covariance";
  double lockout_min_r_inflation = 4.0;
  /** [s] 0: off. A run of rejections of one kind (gated by update(), at least
   *  lockout_rejection_count of them) lasting this long whose innovations agree with each
   *  other (the run's mean of (nu - mean)^T S^-1 (nu - mean) within the gate: the measurements
   *  keep telling one position, unlike a fault that moves with the vehicle such as a frozen
   *  output) re-admits as inflate_covariance, whatever the covariance growth. The measurements
   *  have then disagreed with the prediction by a steady offset for longer than a measurement
   *  fault lasts (an NLOS street lasts tens of seconds), so the prediction is the wrong part:
   *  it took a biased fix at the start or after an outage and its covariance, held small by
   *  the other sensors, would never grow past lockout_covariance_growth_ratio. */
  double lockout_consensus_s = 0.0;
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
  /** The correlated GNSS error's steady-state variance per NED axis [m²]: its driving noise
   *  from now on (no effect when its time constant is 0). */
  void setGnssErrorVariance(const Eigen::Vector3d& variance_ned_m2);
  /** Adds independent noise to the position, velocity and attitude variances (NED, 9 values)
   *  at the current time (after propagateCovariance): the clones' cross-covariances stay. */
  void addNavigationNoise(const Eigen::Matrix<double, 9, 1>& variance);

  /**
   * Gate, update and feedback. `gated` false: no chi² test (decision still recorded with lambda).
   * A rejected update leaves both the state and the covariance unchanged (prediction kept).
   */
  UpdateDecision update(const Measurement& measurement, Time t, bool gated, InsState& state);

  /**
   * Gate and update with a measurement of the cloned poses only (jacobian: dim x 6 n clones):
   * x is corrected through its cross-covariance with the clones. The chi² gate and lock-out
   * guard of update(), a re-admission always with an inflated R.
   */
  UpdateDecision updateClones(UpdateKind kind, const Eigen::VectorXd& innovation,
                              const Eigen::MatrixXd& jacobian, const Eigen::MatrixXd& noise, Time t,
                              bool gated, InsState& state);

  /** The cloned past poses, part of the augmented covariance (cleared by setCovariance). */
  PoseClones& clones() { return clones_; }
  const PoseClones& clones() const { return clones_; }

  /** False on NaN/Inf anywhere, negative variances or a failed Cholesky factorization. */
  bool covarianceHealthy() const;
  /** The cheap part of covarianceHealthy() (no factorization), for use after every update. */
  bool covarianceLooksSane() const;

  /** Clears the lock-out counters (after a re-initialization). */
  void resetGate();
  double gateThreshold(int dim) const { return thresholds_[dim]; }

 private:
  /** The factor of the navigation covariance that puts the innovation at the gate (>= 1). */
  double gateCovarianceInflation(const Measurement& m, double threshold) const;
  /** P <- D P D with D = sqrt(factor) on the position, velocity and attitude states. */
  void inflateNavigationCovariance(double factor);
  /** The chi² test and the lock-out guard; on a re-admission either sets r_inflation > 1 or
   *  inflate_covariance (lockout_readmission). */
  DecisionReason gateDecision(UpdateKind kind, Time t, bool gated, double lambda, double threshold,
                              double predicted_trace, double& r_inflation, bool& inflate_covariance,
                              const Measurement* rejected = nullptr,
                              const Measurement::Noise* s = nullptr);
  struct LockoutState;
  /** The lockout_consensus_s test on the run of rejections of `lock`. */
  bool rejectionsAgree(const LockoutState& lock, Time t, double threshold) const;

  struct LockoutState {
    int consecutive_rejections = 0;
    Time first_rejection_t = 0.0;  ///< of the current run of rejections
    Time last_gated_t = -std::numeric_limits<double>::infinity();  ///< the last gated update
    /** trace(H P H^T) at the last gate pass (NaN: none yet, set at the first rejection). */
    double reference_trace = std::numeric_limits<double>::quiet_NaN();
    double first_rejection_trace = 0.0;  ///< trace(H P H^T) at the first rejection of the run
    /** Innovations and their covariances of the run (lockout_consensus_s > 0 only). */
    std::vector<std::pair<Measurement::Vector, Measurement::Noise>> run;
  };

  ProcessNoise noise_;
  InnovationGateParams gate_;
  ErrorVector continuous_noise_;
  TransitionAccumulator accumulator_;
  CovarianceMatrix covariance_ = CovarianceMatrix::Identity();
  PoseClones clones_;
  std::array<double, kMaxMeasurementDim + 1> thresholds_{};
  std::array<LockoutState, static_cast<int>(UpdateKind::kCount)> lockout_{};
};

}  // namespace ins_ndt_fdie::ins
