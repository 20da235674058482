/** @brief Base of every plugin: an MRPT RTTI object that observes events and publishes its own. */
#pragma once

#include <ins_ndt_fdie/events.h>
#include <ins_ndt_fdie/geodesy.h>
#include <ins_ndt_fdie/sensor_source.h>

#include <mrpt/containers/yaml.h>
#include <mrpt/rtti/CObject.h>
#include <mrpt/system/CObservable.h>
#include <mrpt/system/CObserver.h>
#include <mrpt/system/COutputLogger.h>

#include <map>
#include <string>

namespace ins_ndt_fdie {

enum class HealthLevel { kOk = 0, kWarn = 1, kError = 2 };
const char* toString(HealthLevel level);

/** Plain key/values with a level and a reason; nodelets map it to diagnostic_msgs. */
struct HealthReport {
  HealthLevel level = HealthLevel::kOk;
  std::string reason = "ok";
  std::map<std::string, std::string> values;
};

/** What a pipeline shares with its plugins. */
struct PipelineContext {
  Datum datum;                   ///< one origin shared by all plugins
  std::string config_dir;        ///< folder of the pipeline file, for relative paths
  std::string output_dir;        ///< where plugins may write per-plugin files ("" = nowhere)
  std::string primary_solution;  ///< the pipeline's primary solution ("" = none named)
  std::vector<StaticTransform> static_transforms;  ///< the data's extrinsics (bag /tf_static)
};

/**
 * Plugins derive from this, implement initialize() and the on*() handlers they need, and
 * publish their outputs with publishEvent(). Events arrive synchronously, in stamp order.
 */
class PluginBase : public mrpt::rtti::CObject,
                   public mrpt::system::CObserver,
                   public mrpt::system::CObservable,
                   public mrpt::system::COutputLogger {
  DEFINE_VIRTUAL_MRPT_OBJECT(PluginBase)

 public:
  PluginBase();
  ~PluginBase() override = default;

  /** Reads params (a YAML map; unknown keys are errors) and prepares the plugin. */
  virtual void initialize(const mrpt::containers::yaml& params, const PipelineContext& context) = 0;
  virtual HealthReport health() const = 0;
  /** The defaults of the plugin's Params as YAML (what `ins_ndt_fdie params` prints). */
  virtual mrpt::containers::yaml defaultParams() const = 0;

  /** Hands one event to the plugin's typed handlers (what a pipeline or a nodelet host calls
   *  for each event the plugin observes). */
  void deliver(const mrpt::system::mrptEvent& e) { OnEvent(e); }

  /** The instance name in logs and outputs (defaults to the class name). */
  const std::string& name() const { return name_; }
  void setName(const std::string& name);

 protected:
  void OnEvent(const mrpt::system::mrptEvent& e) override;

  virtual void onImu(const ImuEvent&) {}
  virtual void onGnssFix(const GnssFixEvent&) {}
  virtual void onGnssVelocity(const GnssVelocityEvent&) {}
  virtual void onWheelSpeed(const WheelSpeedEvent&) {}
  virtual void onLidarScan(const LidarScanEvent&) {}
  virtual void onNavState(const NavStateEvent&) {}
  virtual void onNavSolution(const NavSolutionEvent&) {}
  virtual void onScanMatch(const ScanMatchEvent&) {}
  virtual void onFdieDecision(const FdieDecisionEvent&) {}
  virtual void onIntegrity(const IntegrityEvent&) {}
  /** End of input: offline solutions (e.g. an RTS smoother) publish here. */
  virtual void onEndOfData(const EndOfDataEvent&) {}

 private:
  std::string name_;
};

}  // namespace ins_ndt_fdie
