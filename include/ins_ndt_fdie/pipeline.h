/** @brief A pipeline: plugins built by name from YAML, fed by a source, solutions recorded. */
#pragma once

#include <ins_ndt_fdie/plugin_base.h>
#include <ins_ndt_fdie/sensor_source.h>
#include <ins_ndt_fdie/trajectory.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

struct PluginSpec {
  std::string module;      ///< e.g. libins_ndt_fdie_gnss_only.so
  std::string class_name;  ///< e.g. ins_ndt_fdie::GnssOnly
  std::string name;        ///< instance name (defaults to class_name)
  mrpt::containers::yaml params = mrpt::containers::yaml::Map();  ///< merged: file + inline keys
};

/** The parsed pipeline file. */
struct PipelineConfig {
  std::string name;
  std::string path;            ///< file it came from
  std::string datum_source = "first_fix";  ///< first_fix | file
  std::string datum_file;      ///< for datum_source == file (relative to the package root or absolute)
  std::string primary_solution;
  std::string baseline_solution;  ///< for improvement %, empty: the primary
  TopicMap topics;
  std::vector<PluginSpec> plugins;

  /** Parses and validates; throws ConfigError naming file and key. */
  static PipelineConfig fromFile(const std::string& path);
  static PipelineConfig fromYaml(const mrpt::containers::yaml& y, const std::string& path);
};

/** Geodetic records of a solution's epochs (strictly increasing time; empty without a datum). */
Trajectory trajectoryOf(const std::vector<NavSolution>& epochs, const Datum& datum);

/** Collects NavSolution events per solution name, in arrival order. */
class SolutionRecorder : public mrpt::system::CObserver {
 public:
  const std::map<std::string, std::vector<NavSolution>>& solutions() const { return solutions_; }
  /** Geodetic records of one solution (empty if the datum was never set). */
  Trajectory trajectory(const std::string& solution, const Datum& datum) const;

 protected:
  void OnEvent(const mrpt::system::mrptEvent& e) override;

 private:
  std::map<std::string, std::vector<NavSolution>> solutions_;
};

/** Progress callback: fraction in [0, 1] of the source's time span. */
using ProgressCallback = std::function<void(double fraction)>;

class Pipeline {
 public:
  /** Loads modules, creates and initializes every plugin; throws on any error. */
  /** @param output_dir given to plugins for their own files (e.g. per-scan CSV); "" = none. */
  explicit Pipeline(const PipelineConfig& config, const std::string& output_dir = "",
                    const std::vector<StaticTransform>& static_transforms = {});
  ~Pipeline();

  /** Feeds every message of `source` through the plugins, then an EndOfDataEvent. */
  void run(SensorSource& source, const ProgressCallback& progress = {});

  /** Push interface for live hosts (the ROS nodelet), what run() does per message: delivers
   *  one time-ordered source message and everything it causes. */
  void feed(const SensorMessage& msg);
  /** Push interface: the end of input (offline solutions such as RTS publish now). */
  void endOfData(Time last_stamp);

  const PipelineConfig& config() const { return config_; }
  const PipelineContext& context() const { return context_; }
  const std::vector<PluginBase::Ptr>& plugins() const { return plugins_; }
  const SolutionRecorder& recorder() const { return recorder_; }
  /** Counts of messages delivered by stream. */
  const std::map<std::string, size_t>& deliveredByRole() const { return delivered_; }

 private:
  PipelineConfig config_;
  PipelineContext context_;
  std::vector<PluginBase::Ptr> plugins_;
  SolutionRecorder recorder_;
  std::map<std::string, size_t> delivered_;

  /** The sensor side: publishes source messages to the plugins. */
  struct SourcePublisher : public mrpt::system::CObservable {
    using mrpt::system::CObservable::publishEvent;
  } source_publisher_;
};

}  // namespace ins_ndt_fdie
