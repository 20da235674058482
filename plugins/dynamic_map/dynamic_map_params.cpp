/** @brief DynamicMap parameters: consistency checks and the log-odds model. */
#include "dynamic_map_params.h"

#include <cmath>

namespace ins_ndt_fdie {

namespace {
float logOdds(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }
}  // namespace

OccupancyModel OccupancyMapParams::model() const {
  OccupancyModel m;
  m.hit_log_odds = logOdds(hit_probability);
  m.miss_log_odds = logOdds(miss_probability);
  m.clamp_min_log_odds = logOdds(clamp_min_probability);
  m.clamp_max_log_odds = logOdds(clamp_max_probability);
  m.protect_grazed_layer_min_drop_m = static_cast<float>(protect_grazed_layer_min_drop_m);
  return m;
}

std::string DynamicMapParams::check() const {
  if (min_range_m >= max_range_m) return "min_range_m must be below max_range_m";
  for (int i = 0; i < 3; ++i)
    if (body_box_min_m[i] > body_box_max_m[i]) return "body_box_min_m must be <= body_box_max_m";
  for (const OccupancyMapParams* m : {&local_map.map, &drive_map.map})
    if (m->hit_probability >= 1.0 || m->clamp_max_probability >= 1.0 ||
        m->clamp_min_probability <= 0.0 || m->miss_probability <= 0.0)
      return "probabilities must be strictly between 0 and 1 (map sections)";
  return "";
}

}  // namespace ins_ndt_fdie
