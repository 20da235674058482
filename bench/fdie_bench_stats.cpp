/** @brief `bench fdie`: statistics of one run (errors per segment, NEES, FDE and FDI counts). */
#include "fdie_bench_stats.h"

#include "chi2.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie::bench {
namespace {

ComponentStats statsOf(const std::vector<EpochError>& epochs) {
  ComponentStats s;
  for (size_t c = 0; c < kErrorComponentCount; ++c)
    s[c] = computeStatistics(epochs, static_cast<ErrorComponent>(c));
  return s;
}

/** The error of the scan at time t, if the evaluation has an epoch within 1 ms. */
const Eigen::Vector3d* errorAt(const std::map<double, Eigen::Vector3d>& errors, double t) {
  auto it = errors.lower_bound(t - 1e-3);
  if (it == errors.end() || it->first > t + 1e-3) return nullptr;
  return &it->second;
}

/** e^T C^-1 e, or NaN when C is not positive definite. */
double nees(const Eigen::Vector3d& e, const Eigen::Matrix3d& c) {
  const Eigen::LLT<Eigen::Matrix3d> llt(c);
  if (llt.info() != Eigen::Success) return std::nan("");
  return e.dot(llt.solve(e));
}

/** chi2 quantile; Wilson-Hilferty above 1000 dof (relative error < 1e-4 there). */
double chi2(double probability, int dof) {
  if (dof <= 1000) return ins::chi2Quantile(probability, dof);
  const double z = probability > 0.5 ? 1.959964 : -1.959964;  // only the 95 % band's quantiles
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

/** The 3-dof NEES of a scan's calibrated covariance beyond which its error exceeds 3 sigma. */
double threeSigmaNees() { return ins::chi2Quantile(0.9973, 3); }

}  // namespace

const SolutionStats* RunStats::solution(const std::string& name) const {
  for (const SolutionStats& s : solutions)
    if (s.name == name) return &s;
  return nullptr;
}

SolutionStats solutionStats(const SolutionEvaluation& evaluation,
                            const std::vector<std::string>& epoch_segments) {
  SolutionStats out;
  out.name = evaluation.name;
  out.all = statsOf(evaluation.epochs);
  std::map<std::string, std::vector<EpochError>> by_segment;
  for (size_t i = 0; i < evaluation.epochs.size() && i < epoch_segments.size(); ++i)
    by_segment[epoch_segments[i]].push_back(evaluation.epochs[i]);
  for (const auto& [label, epochs] : by_segment) out.by_segment[label] = statsOf(epochs);
  return out;
}

NeesStats neesOf(const std::vector<double>& values, int dof) {
  NeesStats s;
  s.dof = dof;
  double sum = 0.0;
  size_t above = 0;
  const double q975 = ins::chi2Quantile(0.975, dof);
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    sum += v;
    ++s.count;
    above += v > q975;
  }
  if (s.count == 0) return s;
  s.mean = sum / s.count;
  s.above_975 = static_cast<double>(above) / s.count;
  const int total_dof = static_cast<int>(s.count * dof);
  s.band_low = chi2(0.025, total_dof) / s.count;
  s.band_high = chi2(0.975, total_dof) / s.count;
  return s;
}

void addPositionNees(SolutionStats& stats, const std::vector<NavSolution>& states,
                     const std::map<double, Eigen::Vector3d>& position_error_enu,
                     const std::function<std::string(double)>& segment_at) {
  std::vector<double> spatial, horizontal;
  std::map<std::string, std::vector<double>> by_segment;
  for (const NavSolution& s : states) {
    const Eigen::Matrix3d c = s.state.covariance.topLeftCorner<3, 3>();
    if (!(c.diagonal().array() > 0.0).all()) continue;  // unknown
    const Eigen::Vector3d* e = errorAt(position_error_enu, s.state.t);
    if (!e) continue;
    const double v = nees(*e, c);
    spatial.push_back(v);
    by_segment[segment_at(s.state.t)].push_back(v);
    const Eigen::LLT<Eigen::Matrix2d> llt(c.topLeftCorner<2, 2>());
    horizontal.push_back(llt.info() == Eigen::Success ? e->head<2>().dot(llt.solve(e->head<2>()))
                                                      : std::nan(""));
  }
  stats.position_nees = neesOf(spatial, 3);
  stats.horizontal_nees = neesOf(horizontal, 2);
  for (const auto& [label, values] : by_segment)
    stats.position_nees_by_segment[label] = neesOf(values, 3);
}

MatcherStats matcherStats(const std::string& name, const std::vector<TruthScan>& scans,
                          const std::map<double, Eigen::Vector3d>& position_error_enu) {
  MatcherStats out;
  out.name = name;
  std::vector<double> pose_nees, relative_nees, relative_errors;
  std::map<std::string, std::vector<double>> by_segment;
  const TruthScan* previous = nullptr;
  for (const TruthScan& s : scans) {
    ++out.scans;
    ++out.fdi_branches["height." + s.match.fdi_height_branch];
    ++out.fdi_branches["roll." + s.match.fdi_roll_branch];
    if (!s.match.converged) {
      previous = nullptr;
      continue;
    }
    ++out.converged;
    if (const Eigen::Vector3d* e = errorAt(position_error_enu, s.match.t)) {
      const double v = nees(*e, s.match.covariance.topLeftCorner<3, 3>());
      pose_nees.push_back(v);
      by_segment[s.segment].push_back(v);
    }
    // Scan-to-scan: the motion from the previous converged scan of the same window, in the
    // previous body frame, against the truth's; the registration covariance rotated there.
    if (previous && previous->match.window_id == s.match.window_id) {
      const Eigen::Isometry3d estimated =
          previous->match.body_in_map.inverse() * s.match.body_in_map;
      const Eigen::Isometry3d truth = previous->truth_body.inverse() * s.truth_body;
      const Eigen::Vector3d e = estimated.translation() - truth.translation();
      const Eigen::Matrix3d r = previous->match.body_in_map.linear();
      const Eigen::Matrix3d c =
          r.transpose() * s.match.registration_covariance.topLeftCorner<3, 3>() * r;
      relative_nees.push_back(nees(e, c));
      relative_errors.push_back(e.norm());
    }
    previous = &s;
  }
  out.pose_nees = neesOf(pose_nees, 3);
  for (const auto& [label, values] : by_segment)
    out.pose_nees_by_segment[label] = neesOf(values, 3);
  out.relative_nees = neesOf(relative_nees, 3);
  if (out.relative_nees.count > 0) out.relative_scale = std::sqrt(out.relative_nees.mean / 3.0);
  if (!relative_errors.empty()) {
    std::nth_element(relative_errors.begin(), relative_errors.begin() + relative_errors.size() / 2,
                     relative_errors.end());
    out.relative_error_median_m = relative_errors[relative_errors.size() / 2];
  }
  return out;
}

FdeStats fdeStats(const std::vector<FdieDecision>& decisions, const std::vector<TruthScan>& scans,
                  const std::map<double, Eigen::Vector3d>& position_error_enu) {
  FdeStats out;
  std::map<double, const TruthScan*> scan_at;
  for (const TruthScan& s : scans) scan_at[s.match.t] = &s;
  const double limit = threeSigmaNees();
  for (const FdieDecision& d : decisions) {
    ++out.scans;
    ++out.reasons[d.reason];
    if (d.choice == "ins_gnss_lidar")
      ++out.chose_ndt;
    else if (d.choice == "ins_gnss")
      ++out.chose_ins;
    else
      ++out.chose_none;
    const auto it = scan_at.find(d.t);
    const std::string segment = it == scan_at.end() ? "unknown" : it->second->segment;
    auto& [accepted_here, scans_here] = out.accepted_by_segment[segment];
    ++scans_here;
    if (!d.fed_back) continue;
    ++out.accepted;
    ++accepted_here;
    if (it == scan_at.end()) continue;
    if (const Eigen::Vector3d* e = errorAt(position_error_enu, d.t)) {
      const double v = nees(*e, it->second->match.covariance.topLeftCorner<3, 3>());
      out.false_accepts += std::isfinite(v) && v > limit;
    }
  }
  return out;
}

}  // namespace ins_ndt_fdie::bench
