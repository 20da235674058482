/** @brief The fault kinds of `ins_ndt_fdie inject`, their defaults and the --fault syntax. */
#include "bag_fault_injection.h"

#include <map>
#include <sstream>
#include <stdexcept>

namespace ins_ndt_fdie {
namespace {

struct KindDefaults {
  std::string topic;
  double duration_s;
  double magnitude;
  std::string description;
};

const std::map<std::string, KindDefaults>& kindDefaults() {
  static const std::map<std::string, KindDefaults> kinds = {
      {"gnss_jump", {"/gnss/fix", 10.0, 40.0, "fixes moved north by MAGNITUDE m"}},
      {"gnss_frozen", {"/gnss/fix", 10.0, 0.0, "fixes repeat the window's first position"}},
      {"gnss_outage", {"/gnss/fix", 60.0, 0.0, "no fixes"}},
      {"imu_gap", {"/imu/data", 1.0, 0.0, "no IMU messages"}},
      {"imu_saturation",
       {"/imu/data", 2.0, 8.0, "specific force clipped at +-MAGNITUDE m/s^2, rates at 0.5 rad/s"}},
      {"lidar_dropout", {"/velodyne_points", 1.0, 0.0, "no scans"}},
      {"lidar_half_blocked",
       {"/velodyne_points", 10.0, 2.5, "points left of the car stop at a wall MAGNITUDE m away"}},
      {"scan_nan", {"/velodyne_points", 0.0, 0.0, "one scan whose points are all NaN"}},
      {"clock_jump", {"/imu/data", 1.0, 5.0, "header stamps shifted by MAGNITUDE s"}},
      {"stamp_outlier", {"/imu/data", 0.0, 1000.0, "one header stamp MAGNITUDE s ahead"}},
      {"duplicate", {"/imu/data", 1.0, 0.0, "every message written twice"}},
      {"reorder", {"/imu/data", 1.0, 0.0, "consecutive messages swapped in arrival order"}},
      {"wrong_type", {"/gnss/fix", 0.0, 0.0, "a std_msgs/String under the topic's connection"}},
      {"bad_cloud",
       {"/velodyne_points", 0.0, 0.0, "a cloud whose sizes overflow 32 bits (width 2^28+1)"}},
      {"truncate", {"", 0.0, 0.6, "the file cut at MAGNITUDE of its size (mid-chunk)"}},
  };
  return kinds;
}

}  // namespace

const std::vector<std::pair<std::string, std::string>>& faultKinds() {
  static const std::vector<std::pair<std::string, std::string>> list = [] {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& [kind, d] : kindDefaults()) out.emplace_back(kind, d.description);
    return out;
  }();
  return list;
}

BagFault parseBagFault(const std::string& spec) {
  BagFault f;
  const size_t colon = spec.find(':');
  f.kind = spec.substr(0, colon);
  const auto defaults = kindDefaults().find(f.kind);
  if (defaults == kindDefaults().end())
    throw std::invalid_argument("unknown fault kind '" + f.kind + "' (see inject --help)");
  f.topic = defaults->second.topic;
  f.duration_s = defaults->second.duration_s;
  f.magnitude = defaults->second.magnitude;
  std::stringstream options(colon == std::string::npos ? "" : spec.substr(colon + 1));
  std::string option;
  while (std::getline(options, option, ',')) {
    const size_t eq = option.find('=');
    const std::string key = option.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : option.substr(eq + 1);
    if (key == "topic") {
      f.topic = value;
      continue;
    }
    double number = 0.0;
    try {
      size_t used = 0;
      number = std::stod(value, &used);
      if (used != value.size()) throw std::invalid_argument(value);
    } catch (const std::exception&) {
      throw std::invalid_argument("fault '" + spec + "': " + key + " needs a number, got '" +
                                  value + "'");
    }
    if (key == "start")
      f.start_s = number;
    else if (key == "duration")
      f.duration_s = number;
    else if (key == "magnitude")
      f.magnitude = number;
    else
      throw std::invalid_argument("fault '" + spec + "': unknown key '" + key +
                                  "' (topic, start, duration, magnitude)");
  }
  return f;
}

bool actsOnOneMessage(const std::string& kind) {
  const auto d = kindDefaults().find(kind);
  return d != kindDefaults().end() && d->second.duration_s == 0.0 && kind != "truncate";
}

}  // namespace ins_ndt_fdie
