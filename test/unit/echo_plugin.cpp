/** @brief Test plugins registered in the test binary itself. */
#include "echo_plugin.h"

#include <ins_ndt_fdie/config.h>
#include <mrpt/core/initializer.h>

using namespace ins_ndt_fdie;

IMPLEMENTS_MRPT_OBJECT(Echo, ins_ndt_fdie::PluginBase, ins_ndt_fdie_test)
IMPLEMENTS_MRPT_OBJECT(NotAPlugin, mrpt::rtti::CObject, ins_ndt_fdie_test)

MRPT_INITIALIZER(register_ins_ndt_fdie_test_plugins) {
  mrpt::rtti::registerClass(CLASS_ID(ins_ndt_fdie_test::Echo));
  mrpt::rtti::registerClass(CLASS_ID(ins_ndt_fdie_test::NotAPlugin));
}

namespace ins_ndt_fdie_test {

void Echo::initialize(const mrpt::containers::yaml& params, const PipelineContext&) {
  params_ = loadParams<EchoParams>(params, name() + ".params");
}

HealthReport Echo::health() const {
  HealthReport h;
  h.values["samples"] = std::to_string(stamps_seen.size());
  return h;
}

void Echo::onImu(const ImuEvent& e) {
  stamps_seen.push_back(e.stamp_s);
  NavSolution s;
  s.solution = params_.solution_name;
  s.state.t = e.stamp_s;
  s.state.position_enu_m.x() = params_.offset_m + static_cast<double>(stamps_seen.size());
  publishEvent(NavSolutionEvent(s));
}

void Echo::onEndOfData(const EndOfDataEvent&) { end_of_data_seen = true; }

mrpt::containers::yaml Echo::defaultParams() const { return paramsToYaml(EchoParams{}); }

}  // namespace ins_ndt_fdie_test
