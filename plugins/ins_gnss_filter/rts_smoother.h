/** @brief RTS smoother over the stored forward pass of the closed-loop error-state EKF. */
/*
 * Error-state formulation. The forward filter feeds every correction back, so after the
 * updates of epoch k its error estimate is zero around the nominal x+_k, and the prediction of
 * epoch k+1 is zero around x-_{k+1} = f(x+_k) with dx_{k+1} ~ Phi_k dx_k + w. Backwards, with
 * the smoothed state of k+1 known as a whole state x^s_{k+1}:
 *   e_{k+1}  = x^s_{k+1} (-) x-_{k+1}                 (error relative to the prediction)
 *   A_k      = P+_k Phi_k^T (P-_{k+1})^-1
 *   ds_k     = A_k e_{k+1}                            (the forward error estimate is 0)
 *   P^s_k    = P+_k + A_k (P^s_{k+1} - P-_{k+1}) A_k^T
 *   x^s_k    = x+_k (+) ds_k
 * starting from x^s_N = x+_N, P^s_N = P+_N. Epochs are the times with at least one accepted
 * update; Phi of an epoch is the product of all covariance propagations since the previous
 * epoch (between epochs P+ = P- carries no extra information). A re-initialization starts a
 * new segment; segments are smoothed independently.
 */
#pragma once

#include "ins_state.h"

#include <vector>

namespace ins_ndt_fdie::ins {

/** Upper triangle of a symmetric covariance, row by row (253 instead of 484 doubles). */
using PackedCovariance = Eigen::Matrix<double, kStateCount*(kStateCount + 1) / 2, 1>;
PackedCovariance packCovariance(const CovarianceMatrix& covariance);
CovarianceMatrix unpackCovariance(const PackedCovariance& packed);

/** One epoch of the forward pass (about 8 KB). */
struct ForwardEpoch {
  Time t = 0.0;
  bool starts_segment = false;  ///< first epoch after (re-)initialization
  InsState predicted;           ///< x- (before this epoch's updates)
  InsState updated;             ///< x+ (after feedback of all updates at t)
  PackedCovariance predicted_covariance;
  PackedCovariance updated_covariance;
  CovarianceMatrix transition;  ///< Phi from the previous epoch to this one
};

/** Collects the forward pass while the filter runs. */
class ForwardPassStore {
 public:
  /** Starts a segment: x- = x+ = state, P- = P+ = covariance, Phi = I. */
  void startSegment(const InsState& state, const CovarianceMatrix& covariance);
  /** Every covariance propagation: Phi_chain <- Phi * Phi_chain. */
  void addPropagation(const CovarianceMatrix& phi);
  /** Before an accepted update at state.t (opens an epoch unless one is open at that time). */
  void beforeUpdate(const InsState& state, const CovarianceMatrix& covariance);
  /** After an accepted update: the epoch's x+ and P+. */
  void afterUpdate(const InsState& state, const CovarianceMatrix& covariance);

  const std::vector<ForwardEpoch>& epochs() const { return epochs_; }
  void clear();

 private:
  std::vector<ForwardEpoch> epochs_;
  CovarianceMatrix chain_ = CovarianceMatrix::Identity();
  bool has_segment_ = false;
};

struct SmoothedEpoch {
  Time t = 0.0;
  InsState state;
  CovarianceMatrix covariance;
  ErrorVector correction_from_updated;    ///< ds_k: x^s_k = x+_k (+) ds_k
  ErrorVector correction_from_predicted;  ///< e_k: x^s_k = x-_k (+) e_k
  bool starts_segment = false;
};

/** The backward pass over all stored epochs. */
std::vector<SmoothedEpoch> smoothRts(const std::vector<ForwardEpoch>& epochs);

/**
 * Smoothed state at any time t between two epochs of one segment, from the forward nominal
 * state at t (which runs from x+_k to x-_{k+1}): the correction is interpolated linearly
 * between ds_k and e_{k+1}. Outside the epochs' span the forward state is returned.
 */
InsState smoothedStateAt(const std::vector<SmoothedEpoch>& smoothed, const InsState& forward);

}  // namespace ins_ndt_fdie::ins
