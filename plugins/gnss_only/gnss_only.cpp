/** @brief GnssOnly plugin implementation. */
#include "gnss_only.h"

#include <ins_ndt_fdie/config.h>

namespace ins_ndt_fdie {

IMPLEMENTS_MRPT_OBJECT(GnssOnly, PluginBase, ins_ndt_fdie)

namespace {

GnssFixStatus statusFromName(const std::string& name) {
  for (GnssFixStatus s : {GnssFixStatus::kSingle, GnssFixStatus::kSbas, GnssFixStatus::kDgnss,
                          GnssFixStatus::kRtkFloat, GnssFixStatus::kRtkFixed})
    if (name == toString(s)) return s;
  return GnssFixStatus::kSingle;
}

}  // namespace

void GnssOnly::initialize(const mrpt::containers::yaml& params, const PipelineContext& context) {
  params_ = loadParams<GnssOnlyParams>(params, name() + ".params");
  min_status_ = statusFromName(params_.min_fix_status);
  datum_ = context.datum;
}

void GnssOnly::onGnssVelocity(const GnssVelocityEvent& e) { last_velocity_ = e.velocity; }

void GnssOnly::onGnssFix(const GnssFixEvent& e) {
  const GnssFix& fix = e.fix;
  if (static_cast<int>(fix.status) < static_cast<int>(min_status_)) {
    ++fixes_below_min_status_;
    return;
  }
  const Geodetic position{fix.latitude_deg, fix.longitude_deg, fix.height_m};
  if (datum_.setIfUnset(position))
    logFmt(mrpt::system::LVL_INFO, "datum set from the first fix: %.9f %.9f %.3f",
           position.latitude_deg, position.longitude_deg, position.height_m);
  NavSolution out;
  out.solution = params_.solution_name;
  out.state.t = fix.t;
  out.state.position_enu_m = datum_.toEnu(position);
  if (fix.covariance_known) out.state.covariance.topLeftCorner<3, 3>() = fix.covariance_enu_m2;
  if (last_velocity_ && std::abs(last_velocity_->t - fix.t) <= params_.max_velocity_age_s) {
    out.has_velocity = true;
    out.state.velocity_enu_mps = last_velocity_->velocity_enu_mps;
  }
  ++fixes_used_;
  publishEvent(NavSolutionEvent(out));
}

HealthReport GnssOnly::health() const {
  HealthReport h;
  h.values["fixes_used"] = std::to_string(fixes_used_);
  h.values["fixes_below_min_status"] = std::to_string(fixes_below_min_status_);
  if (fixes_used_ == 0) {
    h.level = HealthLevel::kWarn;
    h.reason = "no fix used yet";
  }
  return h;
}

mrpt::containers::yaml GnssOnly::defaultParams() const { return paramsToYaml(GnssOnlyParams{}); }

}  // namespace ins_ndt_fdie
