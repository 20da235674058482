/**
 * @brief The part of a pipeline that one host of a split deployment runs (one nodelet per
 * plugin kind), delivering to its plugins what the whole pipeline would, in the same order.
 *
 * Every event belongs to the cascade of one input (its cause: stamp and stream, the order of
 * TimeOrderingBuffer; after the inputs kEndOfInputs and each plugin's end of data in file
 * order) and sits at a CascadePath in it. A part exchanges with the others the events its
 * plugins publish for remote observers, and progress marks: "every event of mine of a cause
 * up to this one is sent". A part runs the cascade of a cause once it has everything of it:
 *   - from a forward upstream (a remote plugin earlier in the file than the part's first
 *     plugin): its events of that cause, so the part waits for its mark to reach the cause;
 *   - from a feedback upstream (later in the file: the LiDAR registration accepted by the FDE,
 *     fed back into the filter): its events of the causes before, so the part waits for its
 *     mark to reach the last cause it ran. A feedback event of the cause the part just ran is
 *     delivered when it arrives, before the next cause: where the whole pipeline delivers it.
 * Marks only wait for parts earlier in the file within a cause, so the parts cannot wait for
 * each other in a circle. What a part's plugins publish in answer to a feedback event is sent
 * after its mark: an observer elsewhere may then get it after a later input; such events are
 * counted (lateEvents()), none in the shipped pipelines (the filter publishes nothing when it
 * fuses a registration).
 *
 * A time jump backwards in the inputs (a bag played in a loop, a replay restarted) restarts
 * every part, as LivePipeline restarts the whole pipeline: the part that sees it in its own
 * inputs starts a new generation (fresh plugins, marks and queues) and tells its remote
 * observers; a part that hears of a newer generation restarts to it and, if it reads inputs
 * itself, drops its own inputs until they jump back too (the old run's tail). Messages of an
 * older generation are dropped (staleMessages()). Every message carries its generation.
 */
#pragma once

#include <ins_ndt_fdie/pipeline.h>

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/** The input whose cascade an event belongs to, ordered as the inputs are delivered. */
struct CauseKey {
  Time stamp = -1e300;
  std::string stream;
  bool operator<(const CauseKey& o) const {
    return stamp != o.stamp ? stamp < o.stamp : stream < o.stream;
  }
  bool operator<=(const CauseKey& o) const { return !(o < *this); }
  bool operator==(const CauseKey& o) const { return stamp == o.stamp && stream == o.stream; }
};

/** After every input: the point where the hosts stop reading inputs. */
CauseKey endOfInputsCause();
/** The end of data of the plugin at `file_index` (after endOfInputsCause(), in file order). */
CauseKey endOfDataCause(size_t file_index);

/** What a part sends to the parts that observe one of its plugins. */
struct PartMessage {
  std::string plugin;  ///< the hosted plugin that published the event (or whose topic it is)
  CauseKey cause;
  CascadePath path;
  std::shared_ptr<const TimedEvent> event;  ///< nullptr: a progress mark at `cause`
  bool finishing = false;                   ///< the sender's inputs have ended
  std::optional<Geodetic> datum;            ///< the pipeline's datum once set
  uint32_t generation = 0;                  ///< the sender's restarts after time jumps
};

class PipelinePart {
 public:
  using Send = std::function<void(const PartMessage&)>;

  /** @param hosted instance names of the plugins this part runs (checked by Pipeline). */
  /** @param time_jump_s an input older than the newest by more than this [s] restarts the
   *  parts (a new generation; see the file comment). */
  PipelinePart(PipelineConfig config, std::vector<std::string> hosted, std::string output_dir,
               Send send, double time_jump_s = 1.0);
  ~PipelinePart();

  /** Remote plugins the hosted ones observe: the parts' topics to subscribe to. */
  std::vector<std::string> observedRemotePlugins() const;
  /** Hosted plugins that a remote plugin observes: the part's topics to publish on. */
  const std::set<std::string>& remoteObservedPlugins() const { return remote_observed_hosted_; }
  /** Whether a hosted plugin observes the sensors (the part subscribes to the inputs). */
  bool observesSensors() const { return observes_sensors_; }
  void addStaticTransforms(const std::vector<StaticTransform>& transforms);

  /** An input message (counted skips as offline); a time jump backwards restarts the parts. */
  void push(SensorMessage msg);
  /** A message of a remote plugin's part. */
  void receive(const PartMessage& m);
  /** The inputs have ended (also when an upstream part says so). */
  void finish();
  /** Everything of every cause up to the last end of data delivered, nothing pending. */
  bool finished() const;

  /** nullptr until the first cause runs. */
  const Pipeline* pipeline() const { return pipeline_.get(); }
  const InputStats& stats() const { return stats_; }
  size_t lateEvents() const { return late_events_; }
  /** Restarts after time jumps (own or told by another part): the current generation. */
  uint32_t generation() const { return generation_; }
  /** Messages of other parts dropped because they belong to an older generation. */
  size_t staleMessages() const { return stale_messages_; }
  /** "waiting for <plugin>'s mark" or "" (what finish waits for, for a clear timeout). */
  std::string waitingFor() const;
  /** Called with each pipeline built (the host attaches its publishers). */
  void onPipelineCreated(std::function<void(Pipeline&)> callback) {
    on_created_ = std::move(callback);
  }

 private:
  struct OwnCause {
    CauseKey key;
    std::optional<SensorMessage> input;  ///< else the end of inputs or a plugin's end of data
    std::string end_of_data_of;          ///< the hosted plugin told the end of data ("": none)
  };
  void step();
  void releaseInput(SensorMessage msg);
  bool runNextCause();
  void runCause(const CauseKey& cause);
  void deliverLate();
  void deliverRemote(const CauseKey& cause);
  CauseKey lowestMark(const std::set<std::string>& plugins) const;
  CauseKey ownBound() const;
  void advanceTo(const CauseKey& done);
  void ensurePipeline();
  void send(const std::string& plugin, const CascadePath& path,
            std::shared_ptr<const TimedEvent> event);
  /** Sends m stamped with this part's generation. */
  void sendMessage(PartMessage m);
  /** Starts `generation` afresh and tells the remote observers; told by another part, the
   *  own inputs of the old run are dropped until they jump back too. */
  void restart(uint32_t generation, bool told_by_another_part);

  PipelineConfig config_;
  std::vector<std::string> hosted_;
  std::string output_dir_;
  Send send_;
  bool observes_sensors_ = false;
  std::set<std::string> forward_, feedback_, remote_observed_hosted_;
  std::vector<StaticTransform> static_transforms_;
  std::function<void(Pipeline&)> on_created_;
  std::unique_ptr<Pipeline> pipeline_;
  InputStats stats_;
  TimeOrderingBuffer buffer_;
  std::deque<OwnCause> own_;
  CauseKey last_own_;  ///< the newest input released by the buffer
  std::map<CauseKey, std::vector<PartMessage>> remote_;
  std::map<std::string, CauseKey> mark_of_;  ///< per observed remote plugin
  CauseKey done_;      ///< every cause up to it ran here (and the mark says so)
  CauseKey running_;   ///< the cause whose events are being delivered
  CauseKey last_run_;  ///< the newest cause whose events reached the hosted plugins
  double time_jump_s_;
  std::optional<Geodetic> pending_datum_;
  Time last_stamp_ = 0.0;  ///< of the last input, for the end of data
  bool finishing_ = false;
  size_t late_events_ = 0;
  uint32_t generation_ = 0;
  size_t stale_messages_ = 0;
  /** Restarted by another part: own inputs not older than this by time_jump_s are the old
   *  run's tail, dropped until the own inputs jump back too. */
  std::optional<Time> awaiting_jump_from_;
};

}  // namespace ins_ndt_fdie
