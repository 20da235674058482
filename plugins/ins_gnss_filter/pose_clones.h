/** @brief Stochastic cloning: past poses kept in the EKF so that relative pose measurements
 *  between them are fused exactly, however late they arrive. */
#pragma once

#include "ins_state.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <vector>

namespace ins_ndt_fdie::ins {

/** Error of one cloned pose: [dr (NED, m), dphi (NED, rad)], as the state's first blocks. */
constexpr int kCloneDim = 6;

/**
 * The clone part of the augmented error state [x; c_1 .. c_n] (Roumeliotis and Burdick 2002,
 * "Stochastic cloning"): each clone c_i is a copy of the pose error of x at the clone's time
 * t_i. Its nominal pose stays fixed while x moves on; its error stays correlated with x through
 * cross = P_cx (6n x N), which propagation carries forward (P_cx <- P_cx Phi^T) and every
 * update of x corrects, and with the other clones through own = P_cc (6n x 6n). A measurement
 * of the relative pose between two clones (a LiDAR registration between two scans) then
 * updates x through the cross-covariances: the same posterior as fusing it at its own time and
 * re-propagating (exact for a linear system), with no replay of the IMU.
 */
class PoseClones {
 public:
  struct Clone {
    Time t = 0.0;
    InsState nominal;  ///< the nominal state at t, corrected by every update since
  };

  size_t size() const { return clones_.size(); }
  bool empty() const { return clones_.empty(); }
  const std::vector<Clone>& clones() const { return clones_; }
  /** Index of the clone at t (|t_i - t| <= tolerance_s), or -1. */
  int indexOf(Time t, double tolerance_s) const;

  /** Clones the pose of `state` whose covariance (at state.t) is `p`. */
  void add(const InsState& state, const CovarianceMatrix& p);
  /** Drops the clone at `index` (its rows and columns of the augmented covariance). */
  void remove(int index);
  void clear();

  /** After x's covariance was propagated by phi: P_cx <- P_cx Phi^T. */
  void propagate(const CovarianceMatrix& phi);
  /** After x's navigation covariance was scaled by D = sqrt(factor) (kNav first states). */
  void scaleNavigationColumns(int nav_states, double root_factor);

  /**
   * The clones' share of an accepted update of x with Jacobian H (on x only), before x's
   * covariance is updated: hp = H P_xx, S its innovation covariance (factorized). Corrects the
   * clones' nominal poses by K_c nu and their covariances (K_c = P_cx H^T S^-1).
   */
  template <class Jacobian, class HP, class Llt, class Innovation>
  void correctForStateUpdate(const Jacobian& h, const HP& hp, const Llt& s_llt,
                             const Innovation& innovation) {
    if (clones_.empty()) return;
    const Eigen::MatrixXd hc = Eigen::MatrixXd(h) * cross_.transpose();  // H P_xc: m x 6n
    const Eigen::MatrixXd gain = s_llt.solve(hc).transpose();            // K_c: 6n x m
    own_ -= gain * hc;
    cross_ -= gain * Eigen::MatrixXd(hp);
    symmetrize();
    inject(gain * Eigen::VectorXd(innovation));
  }

  /**
   * A measurement of the clones only (Jacobian hc: m x 6n): the gains for x (N x m) and for
   * the clones, with S = hc P_cc hc^T + R. Returns false when S is not positive definite.
   */
  struct CloneUpdate {
    Eigen::MatrixXd s;        ///< innovation covariance
    Eigen::MatrixXd h_cross;  ///< hc P_cx: m x N
    Eigen::MatrixXd h_own;    ///< hc P_cc: m x 6n
  };
  CloneUpdate prepare(const Eigen::MatrixXd& hc, const Eigen::MatrixXd& noise) const;
  /** Applies a prepared update with innovation nu: returns x's correction (N); P_xx is the
   *  caller's to update with the returned gain (P_xx -= K_x h_cross). */
  Eigen::MatrixXd applyUpdate(const CloneUpdate& update, const Eigen::LLT<Eigen::MatrixXd>& llt,
                              const Eigen::VectorXd& innovation, Eigen::VectorXd& state_correction);

  const Eigen::MatrixXd& cross() const { return cross_; }
  const Eigen::MatrixXd& own() const { return own_; }

 private:
  void inject(const Eigen::VectorXd& correction);
  void symmetrize() { own_ = 0.5 * (own_ + own_.transpose()); }

  std::vector<Clone> clones_;
  Eigen::MatrixXd cross_ = Eigen::MatrixXd(0, kStateCount);  ///< P_cx
  Eigen::MatrixXd own_ = Eigen::MatrixXd(0, 0);              ///< P_cc
};

}  // namespace ins_ndt_fdie::ins
