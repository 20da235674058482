/** @brief A pipeline: plugins built by name from YAML, fed by a source, solutions recorded. */
#pragma once

#include <ins_ndt_fdie/plugin_base.h>
#include <ins_ndt_fdie/sensor_source.h>
#include <ins_ndt_fdie/trajectory.h>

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
  std::string path;                        ///< file it came from
  std::string datum_source = "first_fix";  ///< first_fix | file
  std::string datum_file;  ///< for datum_source == file (relative to the package root or absolute)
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
/** The geodetic record of one epoch (the datum must be set). */
TrajectoryRecord trajectoryRecordOf(const NavSolution& epoch, const Datum& datum);

/**
 * Collects NavSolution events per solution name, in arrival order; or, with a sink, hands each
 * epoch to it and keeps only the counts (a long drive's epochs streamed to files, not held).
 */
class SolutionRecorder : public mrpt::system::CObserver {
 public:
  using Sink = std::function<void(const NavSolution&)>;
  /** From now on each epoch goes to `sink` and is not kept in solutions(). */
  void streamTo(Sink sink) { sink_ = std::move(sink); }
  /** The epochs kept (none of those streamed). */
  const std::map<std::string, std::vector<NavSolution>>& solutions() const { return solutions_; }
  /** Epochs received per solution name, kept or streamed. */
  const std::map<std::string, size_t>& epochCounts() const { return counts_; }
  /** Geodetic records of one solution (empty if the datum was never set). */
  Trajectory trajectory(const std::string& solution, const Datum& datum) const;

 protected:
  void OnEvent(const mrpt::system::mrptEvent& e) override;

 private:
  std::map<std::string, std::vector<NavSolution>> solutions_;
  std::map<std::string, size_t> counts_;
  Sink sink_;
};

/**
 * Where an event sits in the delivery order of one input's cascade: the observers' file
 * indices and publication counts from the input to the event, (observer, n, observer, n, ...);
 * the input itself has the empty path. The pipeline's FIFO order is the order of (length,
 * lexicographic path), so a host that gets part of a cascade from elsewhere can merge it.
 */
using CascadePath = std::vector<uint32_t>;
struct CascadeOrder {
  bool operator()(const CascadePath& a, const CascadePath& b) const {
    return a.size() != b.size() ? a.size() < b.size() : a < b;
  }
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
  /** @param hosted instance names of the plugins to build (empty: all). The others are
   *  remote: their events come through enqueueRemote(), and what the hosted plugins publish
   *  for them goes to the onRemoteBound() callback (a split deployment's nodelets). */
  explicit Pipeline(const PipelineConfig& config, const std::string& output_dir = "",
                    const std::vector<StaticTransform>& static_transforms = {},
                    const std::vector<std::string>& hosted = {});
  ~Pipeline();

  /** Feeds every message of `source` through the plugins, then an EndOfDataEvent. */
  void run(SensorSource& source, const ProgressCallback& progress = {});

  /** Push interface for live hosts (the ROS nodelet), what run() does per message: delivers
   *  one time-ordered source message and the whole cascade it causes. */
  void feed(const SensorMessage& msg);
  /** Push interface: the end of input (offline solutions such as RTS publish now). */
  void endOfData(Time last_stamp);

  // Parts of a cascade, for a host that runs some of the plugins (see CascadePath): queue the
  // input and the remote events of one cascade, then deliverQueued() delivers them and what
  // they cause in the order the whole pipeline would.
  void enqueueInput(const SensorMessage& msg);
  /** The end of data for one hosted plugin (the whole pipeline tells each in file order). */
  void enqueueEndOfData(const std::string& plugin, Time last_stamp);
  /** An event published by the remote plugin `sender` at `path` of the current cascade. */
  void enqueueRemote(const std::string& sender, CascadePath path,
                     std::shared_ptr<const TimedEvent> event);
  void deliverQueued() { drain(); }
  /** Called with each event a hosted plugin publishes that a remote plugin observes. */
  using RemoteBound =
      std::function<void(const std::string& sender, const CascadePath&, const TimedEvent&)>;
  void onRemoteBound(RemoteBound callback) { remote_bound_ = std::move(callback); }
  /** Whether a plugin of the file that this pipeline does not host observes `plugin`. */
  bool hasRemoteObserver(const std::string& plugin) const;

  const PipelineConfig& config() const { return config_; }
  const PipelineContext& context() const { return context_; }
  const std::vector<PluginBase::Ptr>& plugins() const { return plugins_; }
  const SolutionRecorder& recorder() const { return recorder_; }
  SolutionRecorder& recorder() { return recorder_; }
  /** Counts of messages delivered by stream. */
  const std::map<std::string, size_t>& deliveredByRole() const { return delivered_; }
  /** Events published by each plugin (by instance name). */
  const std::map<std::string, size_t>& publishedByPlugin() const { return published_; }

  /** Events one source message may cause before the cascade counts as runaway. */
  static constexpr size_t kMaxEventsPerInput = 100000;

 private:
  class OutputTap;
  struct Queued {
    size_t sender;  ///< node: 0 = sensors, i + 1 = file plugin i
    std::shared_ptr<const TimedEvent> event;
    int only_observer = -1;  ///< a file index: the end of data of one plugin
  };
  /** Queues an event published by node `sender` (0: an input) for its observers. */
  void enqueue(size_t sender, const mrpt::system::mrptEvent& e);
  /** Delivers queued events in cascade order until none is left (one input's cascade). */
  void drain();
  void deliverTo(size_t file_index, const CascadePath& path, const TimedEvent& e);

  PipelineConfig config_;
  PipelineContext context_;
  std::vector<PluginBase::Ptr> plugins_;
  SolutionRecorder recorder_;
  std::map<std::string, size_t> delivered_, published_;
  std::vector<PluginBase::Ptr> plugin_of_file_index_;  ///< nullptr: remote
  std::vector<std::vector<size_t>> observers_of_;      ///< node -> file indices of hosted observers
  std::vector<bool> remote_observed_;                  ///< node -> a remote plugin observes it
  std::vector<std::unique_ptr<OutputTap>> taps_;       ///< one per hosted plugin
  std::map<CascadePath, Queued, CascadeOrder> queue_;
  CascadePath delivering_path_;  ///< of the event being delivered, with its observer appended
  uint32_t published_in_handler_ = 0;
  bool delivering_ = false;
  RemoteBound remote_bound_;
};

}  // namespace ins_ndt_fdie
