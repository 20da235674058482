/** @brief Test plugin Relay: answers each event of one kind with one event of another kind. */
#pragma once

#include <ins_ndt_fdie/plugin_base.h>

#include <string>
#include <vector>

namespace ins_ndt_fdie_test {

struct RelayParams {
  std::string on = "imu";          ///< imu | nav_state | scan_match | nav_solution
  std::string emit = "nav_state";  ///< nav_state | scan_match | nav_solution
  template <class V>
  void visit(V& v) {
    v.text("on", on);
    v.text("emit", emit);
  }
};

/**
 * Publishes one `emit` event (same stamp, its own name as source) for every `on` event it
 * receives, and records the stamps of everything it receives by kind: a stand-in for the
 * filter, the matcher and the FDE in tests of the pipeline graph.
 */
class Relay : public ins_ndt_fdie::PluginBase {
  DEFINE_MRPT_OBJECT(Relay, ins_ndt_fdie_test)
 public:
  void initialize(const mrpt::containers::yaml& params,
                  const ins_ndt_fdie::PipelineContext& context) override;
  ins_ndt_fdie::HealthReport health() const override;
  mrpt::containers::yaml defaultParams() const override;

  std::vector<double> imu_seen, nav_states_seen, scan_matches_seen, solutions_seen;
  /** Every event received, in order: "kind@stamp". */
  std::vector<std::string> log;
  int end_of_data_seen = 0;
  int depth = 0, max_depth = 0;  ///< nesting of the handlers (re-entrant delivery)

 protected:
  void onImu(const ins_ndt_fdie::ImuEvent& e) override;
  void onNavState(const ins_ndt_fdie::NavStateEvent& e) override;
  void onScanMatch(const ins_ndt_fdie::ScanMatchEvent& e) override;
  void onNavSolution(const ins_ndt_fdie::NavSolutionEvent& e) override;
  void onEndOfData(const ins_ndt_fdie::EndOfDataEvent& e) override;

 private:
  void received(const std::string& kind, double stamp, std::vector<double>& seen);
  RelayParams params_;
};

}  // namespace ins_ndt_fdie_test
