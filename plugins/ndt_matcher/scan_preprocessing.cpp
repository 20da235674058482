/** @brief Scan preprocessing steps: deskew, ROI, georeferencing helpers. */
#include "scan_preprocessing.h"

#include <ins_ndt_fdie/pose_timeline.h>

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie {

std::string ScanPreprocessingParams::check() const {
  if (min_range_m >= max_range_m) return "min_range_m must be below max_range_m";
  if (min_z_m >= max_z_m) return "min_z_m must be below max_z_m";
  for (int i = 0; i < 3; ++i)
    if (body_box_min_m[i] > body_box_max_m[i]) return "body_box_min_m must be <= body_box_max_m";
  return "";
}

PointCloudXYZ scanPoints(const LidarScan& scan) {
  PointCloudXYZ out;
  out.reserve(scan.points.size());
  for (const LidarPoint& p : scan.points) out.emplace_back(p.x, p.y, p.z);
  return out;
}

DeskewOutcome deskewScan(const LidarScan& scan, const SensorPoseAt& pose_at, int knots) {
  DeskewOutcome out;
  if (!scan.has_point_time || scan.points.empty()) {
    out.points = scanPoints(scan);
    out.reason = scan.points.empty() ? "empty scan" : "no per-point time";
    return out;
  }
  float min_dt = 0.f, max_dt = 0.f;
  for (const LidarPoint& p : scan.points)
    min_dt = std::min(min_dt, p.time_offset_s), max_dt = std::max(max_dt, p.time_offset_s);
  const auto start = pose_at(scan.t);
  if (!start || max_dt - min_dt <= 0.f) {
    out.points = scanPoints(scan);
    out.reason = start ? "all points share one time" : "no pose at the scan start";
    return out;
  }
  // Knot k at time min_dt + k * step: transform from the sensor at that time to the scan start.
  const double step = (max_dt - min_dt) / knots;
  const Eigen::Isometry3d start_inverse = start->inverse();
  std::vector<Eigen::Isometry3f> knot_to_start(knots + 1);
  for (int k = 0; k <= knots; ++k) {
    const auto pose = pose_at(scan.t + min_dt + k * step);
    if (!pose) {
      out.points = scanPoints(scan);
      out.reason = "no pose over the whole sweep";
      return out;
    }
    knot_to_start[k] = (start_inverse * *pose).cast<float>();
  }
  out.points.reserve(scan.points.size());
  for (const LidarPoint& p : scan.points) {
    const double u = (p.time_offset_s - min_dt) / step;
    const int k = std::clamp(static_cast<int>(u), 0, knots - 1);
    const float f = static_cast<float>(u - k);
    const Eigen::Vector3f xyz(p.x, p.y, p.z);
    out.points.push_back((1.f - f) * (knot_to_start[k] * xyz) + f * (knot_to_start[k + 1] * xyz));
  }
  out.deskewed = true;
  return out;
}

PointCloudXYZ extractRegionOfInterest(const PointCloudXYZ& points,
                                      const ScanPreprocessingParams& params) {
  const float min_r2 = params.min_range_m * params.min_range_m;
  const float max_r2 = params.max_range_m * params.max_range_m;
  const Eigen::Vector3f box_min(params.body_box_min_m[0], params.body_box_min_m[1],
                                params.body_box_min_m[2]);
  const Eigen::Vector3f box_max(params.body_box_max_m[0], params.body_box_max_m[1],
                                params.body_box_max_m[2]);
  PointCloudXYZ out;
  out.reserve(points.size());
  for (const Eigen::Vector3f& p : points) {
    const float r2 = p.squaredNorm();
    if (!std::isfinite(r2) || r2 < min_r2 || r2 > max_r2) continue;
    if (p.z() < params.min_z_m || p.z() > params.max_z_m) continue;
    if ((p.array() >= box_min.array()).all() && (p.array() <= box_max.array()).all()) continue;
    out.push_back(p);
  }
  return out;
}

Eigen::Isometry3d mountingTransform(const std::vector<double>& lever_arm_m,
                                    const std::vector<double>& boresight_rpy_deg) {
  const double d = M_PI / 180.0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(boresight_rpy_deg[2] * d, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(boresight_rpy_deg[1] * d, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(boresight_rpy_deg[0] * d, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(lever_arm_m[0], lever_arm_m[1], lever_arm_m[2]);
  return t;
}

SensorPoseAt constantVelocityPoseAt(Time t0, const Eigen::Isometry3d& pose0, Time t1,
                                    const Eigen::Isometry3d& pose1) {
  return [=](Time t) -> std::optional<Eigen::Isometry3d> {
    if (t1 <= t0) return pose1;
    return interpolatePose(pose0, pose1, (t - t0) / (t1 - t0));
  };
}

Time sweepEnd(const LidarScan& scan) {
  float max_dt = 0.f;
  if (scan.has_point_time)
    for (const LidarPoint& p : scan.points)
      if (std::isfinite(p.time_offset_s)) max_dt = std::max(max_dt, p.time_offset_s);
  return scan.t + max_dt;
}

}  // namespace ins_ndt_fdie
