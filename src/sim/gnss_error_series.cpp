/** @brief GnssErrorSeries: CSV reading and interpolation with gaps. */
#include "gnss_error_series.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ins_ndt_fdie::sim {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  return cells;
}

}  // namespace

GnssErrorSeries GnssErrorSeries::fromCsv(const std::string& path, double max_gap_s) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the GNSS error series");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty GNSS error series");
  const std::vector<std::string> header = splitCsv(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
      throw std::runtime_error(path + ": the header has no column '" + name +
                               "' (expected time_s,east_m,north_m,up_m,...)");
    return static_cast<size_t>(it - header.begin());
  };
  const size_t ct = column("time_s"), ce = column("east_m"), cn = column("north_m"),
               cu = column("up_m");
  std::vector<double> t;
  std::vector<Eigen::Vector3d> e;
  for (size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = splitCsv(line);
    try {
      if (cells.size() < header.size()) throw std::invalid_argument("short row");
      const double time = std::stod(cells[ct]);
      const Eigen::Vector3d error(std::stod(cells[ce]), std::stod(cells[cn]), std::stod(cells[cu]));
      if (!std::isfinite(time) || !error.allFinite()) throw std::invalid_argument("not finite");
      if (!t.empty() && time <= t.back()) throw std::invalid_argument("time not increasing");
      t.push_back(time);
      e.push_back(error);
    } catch (const std::exception& ex) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": bad row (" + ex.what() +
                               "): " + line);
    }
  }
  return GnssErrorSeries(std::move(t), std::move(e), max_gap_s);
}

GnssErrorSeries::GnssErrorSeries(std::vector<double> t_s, std::vector<Eigen::Vector3d> error_enu_m,
                                 double max_gap_s)
    : t_s_(std::move(t_s)), error_enu_m_(std::move(error_enu_m)), max_gap_s_(max_gap_s) {
  if (t_s_.size() < 2 || t_s_.size() != error_enu_m_.size())
    throw std::runtime_error("a GNSS error series needs at least two samples");
}

std::optional<Eigen::Vector3d> GnssErrorSeries::at(double t_s) const {
  const double span = duration();
  const double local = t_s_.front() + (t_s - span * std::floor(t_s / span));
  auto hi = std::upper_bound(t_s_.begin(), t_s_.end(), local);
  if (hi == t_s_.end()) return error_enu_m_.back();
  if (hi == t_s_.begin()) return error_enu_m_.front();
  const size_t i = static_cast<size_t>(hi - t_s_.begin());
  const double t0 = t_s_[i - 1], t1 = t_s_[i];
  if (t1 - t0 > max_gap_s_) return std::nullopt;
  const double w = (local - t0) / (t1 - t0);
  return ((1.0 - w) * error_enu_m_[i - 1] + w * error_enu_m_[i]).eval();
}

}  // namespace ins_ndt_fdie::sim
