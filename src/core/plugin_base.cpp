/** @brief PluginBase: RTTI registration and event dispatch to typed handlers. */
#include <ins_ndt_fdie/plugin_base.h>

namespace ins_ndt_fdie {

IMPLEMENTS_VIRTUAL_MRPT_OBJECT(PluginBase, mrpt::rtti::CObject, ins_ndt_fdie)

const char* toString(HealthLevel level) {
  switch (level) {
    case HealthLevel::kOk:
      return "ok";
    case HealthLevel::kWarn:
      return "warn";
    case HealthLevel::kError:
      return "error";
  }
  return "unknown";
}

PluginBase::PluginBase() : mrpt::system::COutputLogger("ins_ndt_fdie::PluginBase") {}

void PluginBase::setName(const std::string& name) {
  name_ = name;
  setLoggerName(name);
}

void PluginBase::OnEvent(const mrpt::system::mrptEvent& e) {
  // Most frequent first: this runs for every IMU sample.
  if (auto* imu = e.getAs<ImuEvent>()) return onImu(*imu);
  if (auto* fix = e.getAs<GnssFixEvent>()) return onGnssFix(*fix);
  if (auto* vel = e.getAs<GnssVelocityEvent>()) return onGnssVelocity(*vel);
  if (auto* speed = e.getAs<WheelSpeedEvent>()) return onWheelSpeed(*speed);
  if (auto* scan = e.getAs<LidarScanEvent>()) return onLidarScan(*scan);
  if (auto* state = e.getAs<NavStateEvent>()) return onNavState(*state);
  if (auto* solution = e.getAs<NavSolutionEvent>()) return onNavSolution(*solution);
  if (auto* match = e.getAs<ScanMatchEvent>()) return onScanMatch(*match);
  if (auto* decision = e.getAs<FdieDecisionEvent>()) return onFdieDecision(*decision);
  if (auto* integrity = e.getAs<IntegrityEvent>()) return onIntegrity(*integrity);
  if (auto* end = e.getAs<EndOfDataEvent>()) return onEndOfData(*end);
}

}  // namespace ins_ndt_fdie
