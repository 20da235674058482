/** @brief Data sources: a pull interface over time-ordered sensor messages, with counted skips. */
#pragma once

#include <ins_ndt_fdie/types.h>

#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace ins_ndt_fdie {

using SensorPayload =
    std::variant<ImuSample, GnssFix, GnssVelocity, WheelSpeed, std::shared_ptr<const LidarScan>>;

/** One message of a source: its stream name (topic or sensor label) and its payload. */
struct SensorMessage {
  std::string stream;
  SensorPayload payload;
};

Time stampOf(const SensorPayload& payload);

/**
 * Counted, reasoned skips: every input that is dropped is counted here by stream and
 * reason (e.g. "/imu/data: non_finite"), so a run reports them at the end.
 */
class InputStats {
 public:
  void countAccepted(const std::string& stream) { ++accepted_[stream]; }
  void countSkip(const std::string& stream, const std::string& reason, size_t count = 1) {
    skipped_[stream + ": " + reason] += count;
  }
  size_t accepted(const std::string& stream) const;
  size_t skipped(const std::string& stream, const std::string& reason) const;
  size_t totalSkipped() const;
  const std::map<std::string, size_t>& acceptedByStream() const { return accepted_; }
  const std::map<std::string, size_t>& skippedByReason() const { return skipped_; }
  /** A multi-line human-readable summary. */
  std::string summary() const;

 private:
  std::map<std::string, size_t> accepted_;
  std::map<std::string, size_t> skipped_;
};

/** Which topic feeds which input role; `required` roles must exist in the data. */
struct TopicMap {
  std::map<std::string, std::string> topic_by_role;  ///< roles: imu, gnss_fix, gnss_velocity, wheel_speed, lidar
  std::vector<std::string> required_roles;
  double reorder_window_s = 0.5;  ///< [s] messages are re-sorted by stamp within this window
  static const std::vector<std::string>& knownRoles();
};

/** A fixed transform between two frames (tf convention: the pose of `child` in `parent`). */
struct StaticTransform {
  std::string parent;
  std::string child;
  Eigen::Isometry3d parent_from_child = Eigen::Isometry3d::Identity();
};

/** The pose of `child` in `parent` through their common root (nullopt if not connected). */
std::optional<Eigen::Isometry3d> lookupStaticTransform(const std::vector<StaticTransform>& tree,
                                                       const std::string& parent,
                                                       const std::string& child);

/** A source of sensor messages in non-decreasing time order. */
class SensorSource {
 public:
  virtual ~SensorSource() = default;
  /** The next message, or nullopt at the end of data. Throws std::runtime_error on fatal errors. */
  virtual std::optional<SensorMessage> next() = 0;
  /** Time span of the data, for progress display ([start, end], NaN when unknown). */
  virtual std::pair<Time, Time> timeSpan() const = 0;
  virtual const InputStats& stats() const = 0;
  /** Sensor extrinsics the data carries (a bag's /tf_static); empty if none. */
  virtual std::vector<StaticTransform> staticTransforms() const { return {}; }
};

/**
 * The checks every source applies, in one place: non-finite values, stamps that repeat or go
 * backwards within a stream, and reordering across streams within a window.
 * Messages are pushed in arrival order and popped in stamp order; equal stamps of different
 * streams pop in stream-name order, so the output does not depend on the arrival order within
 * the window (a bag read from storage and the same bag played over ROS topics match).
 */
class TimeOrderingBuffer {
 public:
  explicit TimeOrderingBuffer(double window_s, InputStats* stats);
  /** Validates and buffers a message (or counts its skip). */
  void push(SensorMessage msg);
  /** Pops the oldest message if it is older than the newest by more than the window. */
  std::optional<SensorMessage> popReady();
  /** Pops the oldest message regardless of the window (call at the end of input). */
  std::optional<SensorMessage> popAny();
  bool empty() const { return queue_.empty(); }

 private:
  double window_s_;
  InputStats* stats_;
  std::map<std::pair<Time, std::string>, SensorMessage> queue_;  ///< (stamp, stream): unique
  std::map<std::string, Time> last_stamp_by_stream_;
  Time newest_ = -std::numeric_limits<double>::infinity();
  Time last_popped_ = -std::numeric_limits<double>::infinity();
};

/** True when every numeric field of the payload is finite (points: see LidarScan handling). */
bool isFinite(const SensorPayload& payload);

}  // namespace ins_ndt_fdie
