/** @brief NDT registrations (ScanMatch) <-> ROS messages (see conversions.h). */
#include "conversion_helpers.h"
#include "conversions.h"

namespace ins_ndt_fdie::ros_conversions {

ins_ndt_fdie_msgs::ScanMatch toRos(const ScanMatch& s, const std::string& source,
                                   const Frames& frames) {
  ins_ndt_fdie_msgs::ScanMatch m;
  m.header.stamp = toRosTime(s.t);
  m.header.frame_id = frames.map;
  m.source = source;
  m.pose = toPose(s.body_in_map), m.prior_pose = toPose(s.prior_body_in_map);
  writeMatrix<6>(s.covariance, m.covariance);
  writeMatrix<6>(s.registration_covariance, m.registration_covariance);
  m.window_id = s.window_id;
  m.fdi_height_branch = s.fdi_height_branch, m.fdi_roll_branch = s.fdi_roll_branch;
  m.matched = s.matched, m.converged = s.converged;
  m.reason = s.reason, m.detail = s.detail;
  m.method = s.used_idm ? "idm_ndt" : "p2d_ndt";
  m.selection_reason = s.selection_reason;
  m.cluster_count = s.cluster_count, m.along_track_share = s.along_track_share;
  m.score = s.score, m.nvtl = s.nvtl, m.overlap_ratio = s.overlap_ratio;
  m.transformation_probability = s.transformation_probability;
  m.min_hessian_eigenvalue = s.min_hessian_eigenvalue;
  m.matched_points = s.matched_points, m.iterations = s.iterations;
  m.subset_iterations = s.subset_iterations, m.overlap_iterations = s.overlap_iterations;
  m.degenerate_directions = s.degenerate_directions;
  m.points_in = s.points_in, m.points_used = s.points_used;
  m.deskew_ms = s.deskew_ms, m.roi_ms = s.roi_ms, m.voxel_ms = s.voxel_ms;
  m.selection_ms = s.selection_ms, m.match_ms = s.match_ms;
  m.window_update_ms = s.window_update_ms, m.total_ms = s.total_ms, m.total_cpu_ms = s.total_cpu_ms;
  return m;
}

ScanMatch fromRos(const ins_ndt_fdie_msgs::ScanMatch& m) {
  ScanMatch s;
  s.t = m.header.stamp.toSec();
  s.body_in_map = fromPose(m.pose), s.prior_body_in_map = fromPose(m.prior_pose);
  s.covariance = readMatrix<6>(m.covariance);
  s.registration_covariance = readMatrix<6>(m.registration_covariance);
  s.window_id = m.window_id;
  s.fdi_height_branch = m.fdi_height_branch, s.fdi_roll_branch = m.fdi_roll_branch;
  s.matched = m.matched, s.converged = m.converged;
  s.reason = m.reason, s.detail = m.detail;
  s.used_idm = m.method == "idm_ndt";
  s.selection_reason = m.selection_reason;
  s.cluster_count = m.cluster_count, s.along_track_share = m.along_track_share;
  s.score = m.score, s.nvtl = m.nvtl, s.overlap_ratio = m.overlap_ratio;
  s.transformation_probability = m.transformation_probability;
  s.min_hessian_eigenvalue = m.min_hessian_eigenvalue;
  s.matched_points = m.matched_points, s.iterations = m.iterations;
  s.subset_iterations = m.subset_iterations, s.overlap_iterations = m.overlap_iterations;
  s.degenerate_directions = m.degenerate_directions;
  s.points_in = m.points_in, s.points_used = m.points_used;
  s.deskew_ms = m.deskew_ms, s.roi_ms = m.roi_ms, s.voxel_ms = m.voxel_ms;
  s.selection_ms = m.selection_ms, s.match_ms = m.match_ms;
  s.window_update_ms = m.window_update_ms, s.total_ms = m.total_ms, s.total_cpu_ms = m.total_cpu_ms;
  return s;
}

}  // namespace ins_ndt_fdie::ros_conversions
