/** @brief kittiOdometryDrift: relative pose errors over path lengths (KITTI devkit). */
#include <ins_ndt_fdie/odometry_drift.h>

#include <cmath>
#include <stdexcept>

namespace ins_ndt_fdie {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

/** Cumulative path length of the reference at every frame. */
std::vector<double> pathLengths(const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<double> s(poses.size(), 0.0);
  for (size_t i = 1; i < poses.size(); ++i)
    s[i] = s[i - 1] + (poses[i].translation() - poses[i - 1].translation()).norm();
  return s;
}

/** The first frame at least `length` beyond `first` along the path, or -1. */
long endFrame(const std::vector<double>& s, size_t first, double length) {
  for (size_t i = first; i < s.size(); ++i)
    if (s[i] >= s[first] + length) return static_cast<long>(i);
  return -1;
}

struct Sums {
  size_t count = 0;
  double translation = 0.0, rotation = 0.0, height = 0.0;
  DriftStatistics statistics(double length_m) const {
    DriftStatistics d;
    d.length_m = length_m;
    d.segments = count;
    if (count == 0) return d;
    d.translation_percent = 100.0 * translation / count;
    d.rotation_deg_per_100m = 100.0 * kRadToDeg * rotation / count;
    d.height_percent = 100.0 * height / count;
    return d;
  }
};

}  // namespace

OdometryDrift kittiOdometryDrift(const std::vector<Eigen::Isometry3d>& reference,
                                 const std::vector<Eigen::Isometry3d>& estimate,
                                 const OdometryDriftOptions& options) {
  if (reference.size() != estimate.size())
    throw std::invalid_argument("kittiOdometryDrift: reference and estimate sizes differ");
  const std::vector<double> s = pathLengths(reference);
  const size_t step = static_cast<size_t>(std::max(1, options.step_frames));
  Sums all;
  OdometryDrift drift;
  for (double length : options.lengths_m) {
    Sums of_length;
    for (size_t first = 0; first < reference.size(); first += step) {
      const long last = endFrame(s, first, length);
      if (last < 0) break;  // later starts end even later
      const Eigen::Isometry3d& rf = reference[first];
      const Eigen::Isometry3d& rl = reference[last];
      const Eigen::Isometry3d& ef = estimate[first];
      const Eigen::Isometry3d& el = estimate[last];
      const Eigen::Isometry3d error = (rf.inverse() * rl).inverse() * (ef.inverse() * el);
      const Eigen::Vector3d end_error =
          rf.linear() * ef.linear().transpose() * (el.translation() - ef.translation()) -
          (rl.translation() - rf.translation());
      ++of_length.count;
      of_length.translation += error.translation().norm() / length;
      of_length.rotation += Eigen::AngleAxisd(error.linear()).angle() / length;
      of_length.height += std::abs(end_error.z()) / length;
    }
    if (of_length.count == 0) continue;
    drift.by_length.push_back(of_length.statistics(length));
    all.count += of_length.count;
    all.translation += of_length.translation;
    all.rotation += of_length.rotation;
    all.height += of_length.height;
  }
  drift.overall = all.statistics(0.0);
  return drift;
}

}  // namespace ins_ndt_fdie
