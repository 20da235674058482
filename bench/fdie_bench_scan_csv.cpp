/** @brief truth_scans_<matcher>.csv of `bench fdie --out` (see fdie_bench_scan_csv.h). */
#include "fdie_bench_scan_csv.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace ins_ndt_fdie::bench {
namespace {

constexpr double kMatchS = 0.02;  ///< [s] an epoch this close is the scan's

template <class Map>
auto nearest(const Map& m, double t) -> decltype(&m.begin()->second) {
  auto it = m.lower_bound(t - kMatchS);
  if (it == m.end() || it->first > t + kMatchS) return nullptr;
  auto next = std::next(it);
  if (next != m.end() && std::abs(next->first - t) < std::abs(it->first - t)) it = next;
  return &it->second;
}

void writeVector(std::ofstream& out, const Eigen::Vector3d* v) {
  for (int i = 0; i < 3; ++i) out << "," << (v ? (*v)(i) : std::nan(""));
}

void writeUpper(std::ofstream& out, const Eigen::Matrix3d* c) {
  const int rows[6] = {0, 0, 0, 1, 1, 2}, cols[6] = {0, 1, 2, 1, 2, 2};
  for (int i = 0; i < 6; ++i) out << "," << (c ? (*c)(rows[i], cols[i]) : std::nan(""));
}

}  // namespace

void writeTruthScansCsv(const std::string& path, const std::vector<TruthScan>& scans,
                        const std::map<double, Eigen::Vector3d>& ndt_errors,
                        const std::vector<NavSolution>& ins_states,
                        const std::map<double, Eigen::Vector3d>& ins_errors,
                        const std::vector<FdieDecision>& decisions) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  std::map<double, Eigen::Matrix3d> ins_covariance;
  for (const NavSolution& s : ins_states)
    ins_covariance[s.state.t] = s.state.covariance.topLeftCorner<3, 3>();
  std::map<double, const FdieDecision*> decision_at;
  for (const FdieDecision& d : decisions) decision_at[d.t] = &d;
  out << "time_s,segment,window_id,converged,used_idm,nvtl,degenerate_directions,clusters,"
         "along_track_share,ndt_e,ndt_n,ndt_u,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz,"
         "reg_xx,reg_xy,reg_xz,reg_yy,reg_yz,reg_zz,reg_att_x,reg_att_y,reg_att_z,"
         "truth_yaw_rad,ins_e,ins_n,ins_u,ins_xx,ins_xy,ins_xz,ins_yy,ins_yz,ins_zz,choice,"
         "reason\n";
  out.precision(9);
  for (const TruthScan& s : scans) {
    const ScanMatch& m = s.match;
    out << std::fixed << std::setprecision(4) << m.t << std::defaultfloat << std::setprecision(9)
        << "," << s.segment << "," << m.window_id << "," << m.converged << "," << m.used_idm << ","
        << m.nvtl << "," << m.degenerate_directions << "," << m.cluster_count << ","
        << m.along_track_share;
    writeVector(out, nearest(ndt_errors, m.t));
    const Eigen::Matrix3d covariance = m.covariance.topLeftCorner<3, 3>();
    const Eigen::Matrix3d registration = m.registration_covariance.topLeftCorner<3, 3>();
    writeUpper(out, &covariance);
    writeUpper(out, &registration);
    for (int i = 3; i < 6; ++i) out << "," << m.registration_covariance(i, i);
    const Eigen::Matrix3d r = s.truth_body.linear();
    out << "," << std::atan2(r(1, 0), r(0, 0));
    writeVector(out, nearest(ins_errors, m.t));
    writeUpper(out, nearest(ins_covariance, m.t));
    const auto d = decision_at.find(m.t);
    if (d == decision_at.end())
      out << ",,\n";
    else
      out << "," << d->second->choice << "," << d->second->reason << "\n";
  }
}

}  // namespace ins_ndt_fdie::bench
