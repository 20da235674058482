/** @brief The NdtMatcher's per-scan CSV writer. */
#include "ndt_scan_csv.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace ins_ndt_fdie {
namespace {

/** printf into a string of the needed length. */
std::string formatted(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string formatted(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list copy;
  va_copy(copy, args);
  const int length = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::vector<char> text(static_cast<size_t>(std::max(length, 0)) + 1);
  std::vsnprintf(text.data(), text.size(), format, args);
  va_end(args);
  return std::string(text.data(), text.size() - 1);
}

/** `text` as one CSV field: quoted, inner quotes doubled. */
std::string csvQuoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

const char* NdtScanCsvWriter::header() {
  return "time_s,matched,converged,reason,used_idm,selection_reason,cluster_count,"
         "along_track_share,score,nvtl,overlap_ratio,min_hessian_eigenvalue,iterations,"
         "points_in,points_used,x_m,y_m,z_m,prior_x_m,prior_y_m,prior_z_m,std_x_m,std_y_m,"
         "std_z_m,deskew_ms,roi_ms,voxel_ms,selection_ms,match_ms,window_update_ms,total_ms,"
         "total_cpu_ms,qw,qx,qy,qz,prior_qw,prior_qx,prior_qy,prior_qz,std_rx_deg,std_ry_deg,"
         "std_rz_deg,transformation_probability,matched_points,subset_iterations,"
         "overlap_iterations,degenerate_directions,detail";
}

NdtScanCsvWriter::NdtScanCsvWriter(const std::string& path) : out_(path) {
  if (!out_) throw std::runtime_error("cannot write " + path);
  out_ << header() << "\n";
}

void NdtScanCsvWriter::write(const ScanMatch& m) {
  const Eigen::Vector3d p = m.body_in_map.translation(), q = m.prior_body_in_map.translation();
  const Eigen::Vector3d sd = m.covariance.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
  const Eigen::Vector3d sd_deg =
      m.covariance.diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt() * (180.0 / M_PI);
  const Eigen::Quaterniond a(m.body_in_map.linear()), b(m.prior_body_in_map.linear());
  out_ << formatted("%.4f,%d,%d,%s,%d,", m.t, m.matched, m.converged, m.reason.c_str(), m.used_idm)
       << csvQuoted(m.selection_reason)
       << formatted(",%d,%.4f,%.3f,%.5f,%.4f,%.4g,%d,%d,%d,", m.cluster_count, m.along_track_share,
                    m.score, m.nvtl, m.overlap_ratio, m.min_hessian_eigenvalue, m.iterations,
                    m.points_in, m.points_used)
       << formatted("%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,", p.x(), p.y(), p.z(), q.x(),
                    q.y(), q.z(), sd.x(), sd.y(), sd.z())
       << formatted("%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,", m.deskew_ms, m.roi_ms, m.voxel_ms,
                    m.selection_ms, m.match_ms, m.window_update_ms, m.total_ms, m.total_cpu_ms)
       << formatted("%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,", a.w(), a.x(), a.y(), a.z(), b.w(),
                    b.x(), b.y(), b.z())
       << formatted("%.4f,%.4f,%.4f,%.5f,%d,%d,%d,%d,", sd_deg.x(), sd_deg.y(), sd_deg.z(),
                    m.transformation_probability, m.matched_points, m.subset_iterations,
                    m.overlap_iterations, m.degenerate_directions)
       << csvQuoted(m.detail) << "\n";
}

}  // namespace ins_ndt_fdie
