/** @brief Test plugin Relay (registered in the test binary itself). */
#include "relay_plugin.h"

#include <ins_ndt_fdie/config.h>
#include <mrpt/core/initializer.h>

#include <algorithm>

using namespace ins_ndt_fdie;

IMPLEMENTS_MRPT_OBJECT(Relay, ins_ndt_fdie::PluginBase, ins_ndt_fdie_test)

MRPT_INITIALIZER(register_ins_ndt_fdie_test_relay) {
  mrpt::rtti::registerClass(CLASS_ID(ins_ndt_fdie_test::Relay));
}

namespace ins_ndt_fdie_test {
namespace {
const std::vector<std::string> kKinds = {"imu", "nav_state", "scan_match", "nav_solution"};
}

void Relay::initialize(const mrpt::containers::yaml& params, const PipelineContext&) {
  params_ = loadParams<RelayParams>(params, name() + ".params");
  if (std::find(kKinds.begin(), kKinds.end(), params_.on) == kKinds.end() ||
      std::find(kKinds.begin() + 1, kKinds.end(), params_.emit) == kKinds.end())
    throw ConfigError(name() + ".params: on/emit: unknown event kind");
}

HealthReport Relay::health() const { return {}; }

mrpt::containers::yaml Relay::defaultParams() const { return paramsToYaml(RelayParams{}); }

void Relay::received(const std::string& kind, double stamp, std::vector<double>& seen) {
  seen.push_back(stamp);
  log.push_back(kind + "@" + std::to_string(stamp));
  if (kind != params_.on) return;
  max_depth = std::max(max_depth, ++depth);
  if (params_.emit == "nav_state") {
    NavState s;
    s.t = stamp;
    publishEvent(NavStateEvent(name(), s));
  } else if (params_.emit == "scan_match") {
    ScanMatch m;
    m.t = stamp;
    publishEvent(ScanMatchEvent(name(), m));
  } else {
    NavSolution s;
    s.solution = name();
    s.state.t = stamp;
    publishEvent(NavSolutionEvent(s));
  }
  --depth;
}

void Relay::onImu(const ImuEvent& e) { received("imu", e.stamp_s, imu_seen); }
void Relay::onNavState(const NavStateEvent& e) {
  received("nav_state", e.stamp_s, nav_states_seen);
}
void Relay::onScanMatch(const ScanMatchEvent& e) {
  received("scan_match", e.stamp_s, scan_matches_seen);
}
void Relay::onNavSolution(const NavSolutionEvent& e) {
  received("nav_solution", e.stamp_s, solutions_seen);
}
void Relay::onEndOfData(const EndOfDataEvent&) { ++end_of_data_seen; }

}  // namespace ins_ndt_fdie_test
