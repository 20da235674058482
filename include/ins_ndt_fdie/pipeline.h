/** @brief A pipeline: plugins built by name from YAML, fed by a source, solutions recorded. */
#pragma once

#include <ins_ndt_fdie/plugin_base.h>
#include <ins_ndt_fdie/sensor_source.h>
#include <ins_ndt_fdie/trajectory.h>

#include <deque>
#include <functional>
#include <memory>
#include <map>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

struct PluginSpec {
  std::string module;      ///< e.g. libins_ndt_fdie_gnss_only.so
  std::string class_name;  ///< e.g. ins_ndt_fdie::GnssOnly
  std::string name;        ///< instance name (defaults to class_name)
  /** Whose events the plugin receives: kSensorsNode and/or other plugins' names, in any
   *  order (cycles allowed). The file's `observes` list, else the sensors and every plugin
   *  listed before this one. */
  std::vector<std::string> observes;
  mrpt::containers::yaml params = mrpt::containers::yaml::Map();  ///< merged: file + inline keys
};

/** The name under which a pipeline file's `observes` lists refer to the data source. */
inline constexpr const char* kSensorsNode = "sensors";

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

/**
 * The plugins of a pipeline file connected as its explicit graph: each plugin receives the
 * events of the nodes it observes (PluginSpec::observes). Delivery is synchronous and
 * deterministic: what a plugin publishes is queued and delivered, in publication order and to
 * its observers in the file's plugin order, after the handler that published it returns; the
 * queue is drained before the next source message. So a cycle (filter -> matcher -> FDE ->
 * filter) delivers each event once to each observer and never recurses; a cascade that does
 * not settle (more than max_events_per_input events for one source message) is an error that
 * names the plugins.
 */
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
   *  one time-ordered source message and the whole cascade it causes. */
  void feed(const SensorMessage& msg);
  /** Push interface: the end of input (offline solutions such as RTS publish now). */
  void endOfData(Time last_stamp);

  const PipelineConfig& config() const { return config_; }
  const PipelineContext& context() const { return context_; }
  const std::vector<PluginBase::Ptr>& plugins() const { return plugins_; }
  const SolutionRecorder& recorder() const { return recorder_; }
  /** Counts of messages delivered by stream. */
  const std::map<std::string, size_t>& deliveredByRole() const { return delivered_; }
  /** Events published by each plugin (by instance name). */
  const std::map<std::string, size_t>& publishedByPlugin() const { return published_; }

  /** Events one source message may cause before the cascade counts as runaway. */
  static constexpr size_t kMaxEventsPerInput = 100000;

 private:
  class OutputTap;
  /** Queues an event of node `sender` (0 = sensors, i + 1 = plugin i) for its observers. */
  void enqueue(size_t sender, const mrpt::system::mrptEvent& e);
  /** Delivers queued events until the queue is empty (the cascade of one input). */
  void drain();

  PipelineConfig config_;
  PipelineContext context_;
  std::vector<PluginBase::Ptr> plugins_;
  SolutionRecorder recorder_;
  std::map<std::string, size_t> delivered_, published_;
  std::vector<std::vector<size_t>> observers_of_;  ///< node -> indices of observing plugins
  std::vector<std::unique_ptr<OutputTap>> taps_;   ///< one per plugin
  std::deque<std::pair<size_t, std::shared_ptr<const TimedEvent>>> queue_;
};

}  // namespace ins_ndt_fdie
