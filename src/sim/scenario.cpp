/** @brief Strict loading of scenario files: sections, list items and cross-field checks. */
#include "scenario.h"

#include <algorithm>
#include <optional>

namespace ins_ndt_fdie::sim {
namespace {

using mrpt::containers::yaml;

const std::vector<std::string> kSections = {"world", "route", "vehicle", "lidar", "imu", "gnss"};

/** Removes `key` from a map and returns its value (if present). */
std::optional<yaml> takeKey(yaml& map, const std::string& key) {
  if (!map.isMap() || !map.has(key)) return std::nullopt;
  yaml value(map.asMap().at(yaml::node_t(key)));
  map.asMap().erase(yaml::node_t(key));
  return value;
}

/** Parses a YAML list of maps, each item strictly, naming `context[i]` in errors. */
template <class Item>
std::vector<Item> parseList(const yaml& list, const std::string& context) {
  if (!list.isSequence()) throw ConfigError(context + ": expected a list of maps");
  std::vector<Item> items;
  const auto& seq = list.asSequence();
  for (size_t i = 0; i < seq.size(); ++i) {
    const std::string item_context = context + "[" + std::to_string(i) + "]";
    if (!seq[i].isMap()) throw ConfigError(item_context + ": expected a map");
    items.push_back(loadParams<Item>(yaml(seq[i]), item_context));
  }
  return items;
}

/** Loads a section that may hold list keys: lists are split off before the strict load. */
template <class Params>
Params loadSection(const yaml& root, const std::string& section, const std::string& source,
                   const std::vector<std::string>& list_keys, std::vector<yaml>* lists) {
  yaml node = yaml::Map();
  if (root.has(section)) node = yaml(root.asMap().at(yaml::node_t(section)));
  if (node.isNullNode()) node = yaml::Map();
  if (!node.isMap()) throw ConfigError(source + ": section '" + section + "': expected a map");
  for (const auto& key : list_keys) {
    auto value = takeKey(node, key);
    lists->push_back(value ? *value : yaml());
  }
  return loadParams<Params>(node, source + ": " + section);
}

void requireOrdered(double lo, double hi, const std::string& context, const std::string& key) {
  if (lo > hi) throw ConfigError(context + ": key '" + key + "': min exceeds max");
}

void checkWorld(const WorldParams& w, const std::string& context) {
  requireOrdered(w.canyon_height_min_m, w.canyon_height_max_m, context, "canyon_height_min_m");
  requireOrdered(w.city_height_min_m, w.city_height_max_m, context, "city_height_min_m");
  requireOrdered(w.low_height_min_m, w.low_height_max_m, context, "low_height_min_m");
  if (w.street_width_m + 2.0 * w.sidewalk_m > 0.8 * w.block_pitch_m)
    throw ConfigError(context + ": key 'street_width_m': street and sidewalks leave no block");
}

void checkRoute(const RouteParams& r, const std::string& context) {
  if (r.legs.empty()) throw ConfigError(context + ": key 'legs': at least one leg is required");
  if (!r.closed && r.laps != 1)
    throw ConfigError(context + ": key 'laps': more than one lap needs closed: true");
}

}  // namespace

const std::vector<std::string>& segmentLabels() {
  static const std::vector<std::string> labels = {"open_sky", "canyon", "feature_poor", "tunnel",
                                                  "intersection_dynamic"};
  return labels;
}

Scenario parseScenario(const yaml& root_in, const std::string& context) {
  yaml root = root_in;
  if (root.isNullNode()) root = yaml::Map();
  if (!root.isMap()) throw ConfigError(context + ": expected a map at the top level");
  Scenario s;
  s.source = context;
  for (const auto& [key_node, value] : root.asMap()) {
    const std::string key = key_node.as<std::string>();
    const std::vector<std::string> scalars = {"name", "seed", "duration_s"};
    if (std::find(kSections.begin(), kSections.end(), key) == kSections.end() &&
        std::find(scalars.begin(), scalars.end(), key) == scalars.end())
      throw ConfigError(context + ": unknown key '" + key +
                        "'; known keys: {name, seed, duration_s, world, route, vehicle, lidar, "
                        "imu, gnss}");
  }
  yaml header = root;  // the top-level scalars
  for (const auto& section : kSections) takeKey(header, section);
  s.header = loadParams<ScenarioHeader>(header, context);

  std::vector<yaml> world_lists;
  s.world = loadSection<WorldParams>(root, "world", context, {"ground_ramps", "extra_boxes"},
                                     &world_lists);
  if (!world_lists[0].isNullNode())
    s.world.ground_ramps =
        parseList<GroundRampParams>(world_lists[0], context + ": world.ground_ramps");
  if (!world_lists[1].isNullNode())
    s.world.extra_boxes =
        parseList<ExtraBoxParams>(world_lists[1], context + ": world.extra_boxes");
  checkWorld(s.world, context + ": world");

  std::vector<yaml> route_lists;
  s.route = loadSection<RouteParams>(root, "route", context, {"legs"}, &route_lists);
  if (!route_lists[0].isNullNode())
    s.route.legs = parseList<LegParams>(route_lists[0], context + ": route.legs");

  std::vector<yaml> none;
  s.vehicle = loadSection<VehicleParams>(root, "vehicle", context, {}, &none);
  s.lidar = loadSection<LidarParams>(root, "lidar", context, {}, &none);
  checkRoute(s.route, context + ": route");  // after every key was checked
  if (root.has("imu")) s.imu_section = yaml(root.asMap().at(yaml::node_t("imu")));
  if (root.has("gnss")) s.gnss_section = yaml(root.asMap().at(yaml::node_t("gnss")));
  return s;
}

Scenario loadScenario(const std::string& path) { return parseScenario(loadYamlFile(path), path); }

}  // namespace ins_ndt_fdie::sim
