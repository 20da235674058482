/** @brief PoseTimeline: interpolation and bounded extrapolation of poses in time. */
#include <ins_ndt_fdie/pose_timeline.h>

#include <algorithm>

namespace ins_ndt_fdie {

Eigen::Isometry3d interpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                  double f) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  Eigen::Quaterniond q;
  if (f >= 0.0 && f <= 1.0) {
    q = qa.slerp(f, qb);
  } else {  // extrapolate the relative rotation: qa * (qa^-1 qb)^f
    const Eigen::AngleAxisd delta(qa.conjugate() * qb);
    q = qa * Eigen::Quaterniond(Eigen::AngleAxisd(delta.angle() * f, delta.axis()));
  }
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = q.normalized().toRotationMatrix();
  out.translation() = a.translation() + f * (b.translation() - a.translation());
  return out;
}

PoseTimeline::PoseTimeline(double max_age_s, double max_extrapolation_s)
    : max_age_s_(max_age_s), max_extrapolation_s_(max_extrapolation_s) {}

bool PoseTimeline::add(Time t, const Eigen::Isometry3d& pose) {
  if (!poses_.empty() && t <= poses_.back().first) return false;
  poses_.emplace_back(t, pose);
  while (poses_.size() > 2 && poses_.front().first < t - max_age_s_) poses_.pop_front();
  return true;
}

std::optional<Eigen::Isometry3d> PoseTimeline::at(Time t) const {
  if (poses_.empty()) return std::nullopt;
  if (poses_.size() == 1) {
    if (std::abs(t - poses_.front().first) > max_extrapolation_s_) return std::nullopt;
    return poses_.front().second;
  }
  if (t < poses_.front().first - max_extrapolation_s_ ||
      t > poses_.back().first + max_extrapolation_s_)
    return std::nullopt;
  auto upper = std::upper_bound(poses_.begin(), poses_.end(), t,
                                [](Time value, const auto& p) { return value < p.first; });
  if (upper == poses_.begin()) ++upper;  // before the span: first two poses
  if (upper == poses_.end()) --upper;    // after the span: last two poses
  const auto lower = std::prev(upper);
  const double f = (t - lower->first) / (upper->first - lower->first);
  return interpolatePose(lower->second, upper->second, f);
}

std::optional<Eigen::Isometry3d> PoseTimeline::extrapolated(Time t, double baseline_s) const {
  if (poses_.size() < 3 || t <= poses_.back().first) return at(t);
  if (t > poses_.back().first + max_extrapolation_s_) return std::nullopt;
  const Time newest_t = poses_.back().first;
  auto base = std::prev(poses_.end(), 2);  // the last two poses at least
  while (base != poses_.begin() && newest_t - base->first < baseline_s) --base;
  const double f = (t - base->first) / (newest_t - base->first);
  return interpolatePose(base->second, poses_.back().second, f);
}

}  // namespace ins_ndt_fdie
