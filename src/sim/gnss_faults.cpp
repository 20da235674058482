/** @brief Injected GNSS faults: strict parsing, application to the receiver output, CSV. */
#include "gnss_faults.h"

#include <algorithm>
#include <fstream>
#include <numeric>
#include <stdexcept>

namespace ins_ndt_fdie::sim {

std::vector<GnssFaultParams> parseGnssFaults(const mrpt::containers::yaml& list,
                                             const std::string& context) {
  std::vector<GnssFaultParams> faults;
  if (list.isNullNode()) return faults;
  if (!list.isSequence()) throw ConfigError(context + ": expected a list of maps");
  const auto& seq = list.asSequence();
  for (size_t i = 0; i < seq.size(); ++i) {
    const std::string item = context + "[" + std::to_string(i) + "]";
    if (!seq[i].isMap()) throw ConfigError(item + ": expected a map");
    GnssFaultParams f = loadParams<GnssFaultParams>(mrpt::containers::yaml(seq[i]), item);
    if (f.type != "jump" && (f.east_m != 0.0 || f.north_m != 0.0 || f.up_m != 0.0))
      throw ConfigError(item + ": keys 'east_m', 'north_m', 'up_m' apply to jumps only, not to " +
                        f.type);
    faults.push_back(f);
  }
  std::vector<size_t> order(faults.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return faults[a].start_s < faults[b].start_s; });
  for (size_t k = 1; k < order.size(); ++k) {
    const GnssFaultParams& earlier = faults[order[k - 1]];
    if (faults[order[k]].start_s < earlier.start_s + earlier.duration_s)
      throw ConfigError(context + "[" + std::to_string(order[k]) + "]: key 'start_s' (" +
                        std::to_string(faults[order[k]].start_s) + ") overlaps " + context + "[" +
                        std::to_string(order[k - 1]) + "], which lasts until " +
                        std::to_string(earlier.start_s + earlier.duration_s) + " s");
  }
  std::sort(faults.begin(), faults.end(), [](const GnssFaultParams& a, const GnssFaultParams& b) {
    return a.start_s < b.start_s;
  });
  return faults;
}

GnssFaultInjector::GnssFaultInjector(std::vector<GnssFaultParams> faults, Datum datum)
    : faults_(std::move(faults)), datum_(std::move(datum)) {}

const GnssFaultParams* GnssFaultInjector::apply(double scenario_t,
                                                const Eigen::Vector3d& true_antenna_enu_m,
                                                GnssReceiverOutput& out) {
  const GnssFaultParams* active = nullptr;
  for (const GnssFaultParams& f : faults_)
    if (f.contains(scenario_t)) active = &f;
  if (active && active->type == "outage") {
    out.has_fix = false;
    out.fix.status = GnssFixStatus::kNoFix;
  } else if (active && active->type == "freeze") {
    const Time t = out.fix.t;
    if (last_delivered_) {
      out = *last_delivered_;
      out.error_enu_m = last_measured_enu_m_ - true_antenna_enu_m;
    } else {
      out.has_fix = false;
      out.fix.status = GnssFixStatus::kNoFix;
    }
    out.fix.t = out.velocity.t = t;
  } else if (active && out.has_fix) {  // jump
    out.error_enu_m += Eigen::Vector3d(active->east_m, active->north_m, active->up_m);
    const Geodetic measured = datum_.toGeodetic(true_antenna_enu_m + out.error_enu_m);
    out.fix.latitude_deg = measured.latitude_deg;
    out.fix.longitude_deg = measured.longitude_deg;
    out.fix.height_m = measured.height_m;
  }
  if (out.has_fix && !(active && active->type == "freeze")) {
    last_delivered_ = out;
    last_measured_enu_m_ = true_antenna_enu_m + out.error_enu_m;
  }
  return active;
}

void writeGnssFaultsCsv(const std::string& path, const std::vector<GnssFaultParams>& faults,
                        double start_time_s) {
  std::ofstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot write the faults file");
  file << "start_s,end_s,type,east_m,north_m,up_m\n";
  file.precision(3);
  file << std::fixed;
  for (const GnssFaultParams& f : faults)
    file << start_time_s + f.start_s << "," << start_time_s + f.start_s + f.duration_s << ","
         << f.type << "," << f.east_m << "," << f.north_m << "," << f.up_m << "\n";
  if (!file) throw std::runtime_error(path + ": write failed");
}

}  // namespace ins_ndt_fdie::sim
