/** @brief A recorded GNSS position error series (fix minus reference, ENU) replayed in the
 * simulator. */
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace ins_ndt_fdie::sim {

/**
 * The position errors of a real receiver against its reference, e.g. the `errors_gnss_only.csv`
 * that `ins_ndt_fdie run --pipeline gnss_only.yaml --reference R` writes for UrbanNav (columns
 * time_s, east_m, north_m, up_m; others ignored). at(t) interpolates linearly between samples
 * and repeats the series after its end; where the recording has a gap longer than max_gap_s
 * (the real receiver had no fix) it returns nothing, so the outages are replayed too.
 */
class GnssErrorSeries {
 public:
  /** Throws std::runtime_error naming the file and line for a missing file or a bad row. */
  static GnssErrorSeries fromCsv(const std::string& path, double max_gap_s = 2.5);
  GnssErrorSeries(std::vector<double> t_s, std::vector<Eigen::Vector3d> error_enu_m,
                  double max_gap_s);

  /** The error at t seconds after the series start (wrapping), or nothing inside a gap. */
  std::optional<Eigen::Vector3d> at(double t_s) const;
  double duration() const { return t_s_.back() - t_s_.front(); }
  size_t size() const { return t_s_.size(); }

 private:
  std::vector<double> t_s_;
  std::vector<Eigen::Vector3d> error_enu_m_;
  double max_gap_s_;
};

}  // namespace ins_ndt_fdie::sim
