/**
 * @brief Health of a live host's inputs: messages per stream, skips by stream and reason, and
 * the input topics that never arrived, inputs in an unexpected frame and inputs whose
 * extrinsics are not in the static transforms, as a HealthReport (the nodelet's /diagnostics
 * entry).
 */
#pragma once

#include <ins_ndt_fdie/plugin_base.h>
#include <ins_ndt_fdie/sensor_source.h>

#include <map>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

class InputHealth {
 public:
  /** @param missing_after_s [s] of data time after which a silent topic is reported. */
  void configure(const TopicMap& topics, double missing_after_s);
  /** Skips counted while decoding messages (before the ordering checks). */
  InputStats& decodeStats() { return decode_stats_; }
  /** A message of `stream` with data stamp t (NaN: unknown) arrived, before any check. */
  void received(const std::string& stream, Time t);

  /**
   * Messages of `stream` must be in `frame` (the frame the plugins' extrinsics are for): others
   * are counted skips (wrong_frame_id). Unless frame is `base_frame`, the static transform
   * base_frame <- frame is expected too: when the plugins are built without it (they then use
   * their params' mounting), the stream's messages they get are counted.
   */
  void expectFrame(const std::string& stream, const std::string& frame,
                   const std::string& base_frame);
  /** False (a counted skip) when `stream` expects another frame than frame_id. */
  bool acceptFrame(const std::string& stream, const std::string& frame_id);
  void transformsReceived(const std::vector<StaticTransform>& transforms);
  /** The plugins were built now, with the transforms received so far. */
  void pipelineCreated();
  /** "no tf PARENT <- CHILD for STREAM" when the running plugins were built without it. */
  std::string missingTransform(const std::string& stream) const;
  /**
   * "stream: reason" of a skip counted since the last call (in decodeStats() or in `ordering`,
   * the pipeline's checks), or "" if there was none.
   */
  std::string newSkip(const InputStats& ordering);
  /**
   * ok; warn when messages were skipped or an optional topic is silent; error when a required
   * topic is silent. Values: received and skipped counts per stream and reason.
   */
  HealthReport report(const InputStats& ordering) const;

 private:
  TopicMap topics_;
  double missing_after_s_ = 5.0;
  InputStats decode_stats_;
  std::map<std::string, size_t> received_;
  Time first_ = NAN, newest_ = NAN;
  std::map<std::string, size_t> seen_skips_;
  struct ExpectedFrame {
    std::string frame, base_frame;
    bool pipeline_without_transform = false;  ///< the running plugins were built without it
    size_t without_transform = 0;             ///< messages of the stream those plugins got
  };
  bool transformKnown(const ExpectedFrame& e) const;
  std::map<std::string, ExpectedFrame> expected_frames_;  ///< by stream
  std::vector<StaticTransform> transforms_;
};

}  // namespace ins_ndt_fdie
