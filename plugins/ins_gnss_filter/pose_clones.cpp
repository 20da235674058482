/** @brief PoseClones: the clone block of the augmented covariance and its updates. */
#include "pose_clones.h"

#include <cmath>

namespace ins_ndt_fdie::ins {
namespace {

/** The clone's error as the first two blocks of a full error vector (for injectErrorState). */
ErrorVector cloneErrorAsState(const Eigen::Ref<const Eigen::VectorXd>& clone_error) {
  ErrorVector error = ErrorVector::Zero();
  error.segment<3>(StateIndex::kPosition) = clone_error.head<3>();
  error.segment<3>(StateIndex::kAttitude) = clone_error.tail<3>();
  return error;
}

/** Rows of the state's pose error [dr, dphi] (6 x N selection). */
Eigen::Matrix<double, kCloneDim, kStateCount> poseSelection() {
  Eigen::Matrix<double, kCloneDim, kStateCount> j =
      Eigen::Matrix<double, kCloneDim, kStateCount>::Zero();
  j.block<3, 3>(0, StateIndex::kPosition).setIdentity();
  j.block<3, 3>(3, StateIndex::kAttitude).setIdentity();
  return j;
}

}  // namespace

int PoseClones::indexOf(Time t, double tolerance_s) const {
  for (size_t i = 0; i < clones_.size(); ++i)
    if (std::abs(clones_[i].t - t) <= tolerance_s) return static_cast<int>(i);
  return -1;
}

void PoseClones::add(const InsState& state, const CovarianceMatrix& p) {
  const Eigen::Matrix<double, kCloneDim, kStateCount> j = poseSelection();
  const int n = static_cast<int>(own_.rows());
  Eigen::MatrixXd cross(n + kCloneDim, kStateCount);
  cross.topRows(n) = cross_;
  cross.bottomRows<kCloneDim>() = j * p;  // P_{c_new, x} = J P
  Eigen::MatrixXd own(n + kCloneDim, n + kCloneDim);
  own.topLeftCorner(n, n) = own_;
  // P_{c_old, c_new} = P_{c_old, x} J^T: the old clones' correlation with the cloned pose.
  own.topRightCorner(n, kCloneDim) = cross_ * j.transpose();
  own.bottomLeftCorner(kCloneDim, n) = own.topRightCorner(n, kCloneDim).transpose();
  own.bottomRightCorner<kCloneDim, kCloneDim>() = j * p * j.transpose();
  cross_.swap(cross);
  own_.swap(own);
  clones_.push_back({state.t, state});
}

void PoseClones::remove(int index) {
  const int n = static_cast<int>(own_.rows());
  const int first = index * kCloneDim, after = n - first - kCloneDim;
  Eigen::MatrixXd cross(n - kCloneDim, kStateCount);
  cross.topRows(first) = cross_.topRows(first);
  cross.bottomRows(after) = cross_.bottomRows(after);
  Eigen::MatrixXd own(n - kCloneDim, n - kCloneDim);
  own.topLeftCorner(first, first) = own_.topLeftCorner(first, first);
  own.topRightCorner(first, after) = own_.topRightCorner(first, after);
  own.bottomLeftCorner(after, first) = own_.bottomLeftCorner(after, first);
  own.bottomRightCorner(after, after) = own_.bottomRightCorner(after, after);
  cross_.swap(cross);
  own_.swap(own);
  clones_.erase(clones_.begin() + index);
}

void PoseClones::clear() {
  clones_.clear();
  cross_.resize(0, kStateCount);
  own_.resize(0, 0);
}

void PoseClones::propagate(const CovarianceMatrix& phi) {
  if (!clones_.empty()) cross_ = cross_ * phi.transpose();
}

void PoseClones::scaleNavigationColumns(int nav_states, double root_factor) {
  if (!clones_.empty()) cross_.leftCols(nav_states) *= root_factor;
}

PoseClones::CloneUpdate PoseClones::prepare(const Eigen::MatrixXd& hc,
                                            const Eigen::MatrixXd& noise) const {
  CloneUpdate u;
  u.h_cross = hc * cross_;
  u.h_own = hc * own_;
  u.s = u.h_own * hc.transpose() + noise;
  u.s = 0.5 * (u.s + u.s.transpose());
  return u;
}

Eigen::MatrixXd PoseClones::applyUpdate(const CloneUpdate& u,
                                        const Eigen::LLT<Eigen::MatrixXd>& llt,
                                        const Eigen::VectorXd& innovation,
                                        Eigen::VectorXd& state_correction) {
  const Eigen::MatrixXd state_gain = llt.solve(u.h_cross).transpose();  // K_x: N x m
  const Eigen::MatrixXd clone_gain = llt.solve(u.h_own).transpose();    // K_c: 6n x m
  state_correction = state_gain * innovation;
  own_ -= clone_gain * u.h_own;
  cross_ -= clone_gain * u.h_cross;
  symmetrize();
  inject(clone_gain * innovation);
  return state_gain;
}

void PoseClones::inject(const Eigen::VectorXd& correction) {
  for (size_t i = 0; i < clones_.size(); ++i)
    injectErrorState(cloneErrorAsState(correction.segment<kCloneDim>(kCloneDim * i)),
                     clones_[i].nominal);
}

}  // namespace ins_ndt_fdie::ins
