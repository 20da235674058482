/** @brief Data sources: a pull interface over time-ordered sensor messages, with counted skips. */
#pragma once

#include <ins_ndt_fdie/types.h>

#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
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

/** The skip reasons that more than one source reports (one spelling for every reader). */
namespace skip_reason {
inline constexpr char kNonFinite[] = "non_finite";     ///< a non-finite field or stamp
inline constexpr char kOutOfRange[] = "out_of_range";  ///< finite but impossible (latitude > 90)
inline constexpr char kDuplicateStamp[] = "duplicate_stamp";  ///< same stamp as the last one
inline constexpr char kStampBackwards[] = "stamp_backwards";  ///< older than the stream's last
inline constexpr char kOutOfOrder[] = "out_of_order";         ///< later than the reorder window
inline constexpr char kStampJump[] = "stamp_jump";  ///< ahead of the clock, then contradicted
inline constexpr char kNoFixStatus[] = "no_fix_status";
inline constexpr char kNonFinitePoint[] = "non_finite_point";  ///< counts points, not scans
inline constexpr char kBadPointTime[] = "bad_point_time";      ///< counts points, not scans
inline constexpr char kNoPointTime[] = "no_point_time";
inline constexpr char kEmptyScan[] = "empty_scan";
inline constexpr char kUndecodableScan[] = "undecodable_scan";
}  // namespace skip_reason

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
  std::map<std::string, std::string>
      topic_by_role;  ///< roles: imu, gnss_fix, gnss_velocity, wheel_speed, lidar
  std::vector<std::string> required_roles;
  double reorder_window_s = 0.5;  ///< [s] messages are re-sorted by stamp within this window
  /// [s] a stamp this far ahead of every stream is a clock jump to confirm (TimeOrderingBuffer)
  double max_stamp_jump_s = 1.0;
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
 * backwards within a stream, reordering across streams within a window, and clock jumps.
 * Messages are pushed in arrival order and popped in stamp order; equal stamps of different
 * streams pop in stream-name order, so the output does not depend on the arrival order within
 * the window (a bag read from storage and the same bag played over ROS topics match).
 *
 * Clock jumps: a message stamped more than `max_stamp_jump_s` ahead of the newest accepted
 * stamp of all streams is held, not accepted, until the data decide what it is:
 * - another stream's message at the new time (a recording paused and resumed, every clock
 *   jumped together), or the stream alone consistently ahead for longer than
 *   `2 * max_stamp_jump_s` while no other stream speaks: a genuine jump, the held messages
 *   are accepted;
 * - the stream's own next message back at the old time (one corrupt stamp), or another
 *   stream's message at the old time (this stream's clock alone jumped): the held messages
 *   are skipped as `stamp_jump` and the stream goes on from its last good stamp.
 * So one bad stamp costs one message, not the rest of the stream.
 */
class TimeOrderingBuffer {
 public:
  static constexpr double kDefaultMaxStampJumpS = 1.0;  ///< [s]
  explicit TimeOrderingBuffer(double window_s, InputStats* stats,
                              double max_stamp_jump_s = kDefaultMaxStampJumpS);
  /** Validates and buffers a message (or counts its skip). */
  void push(SensorMessage msg);
  /** Pops the oldest message if it is older than the newest by more than the window. */
  std::optional<SensorMessage> popReady();
  /** Pops the oldest message regardless of the window (call at the end of input; releases
   *  held messages that nothing contradicted). */
  std::optional<SensorMessage> popAny();
  bool empty() const { return queue_.empty() && held_.messages.empty(); }

 private:
  /** Messages of one stream stamped ahead of the clock, waiting for a decision. */
  struct HeldJump {
    std::string stream;
    std::vector<SensorMessage> messages;
    Time first = 0.0, last = 0.0;
  };
  /** True when the stamp repeats or goes back on the stream's last accepted one (counted). */
  bool repeatsOrGoesBack(const std::string& stream, Time t);
  /** Decides the held jump with the next message; true when the message joined the held run. */
  bool decideHeldJump(SensorMessage& msg, Time t);
  void hold(SensorMessage msg, Time t);
  void releaseHeld();
  void dropHeld();
  void accept(SensorMessage msg, Time t);

  double window_s_;
  InputStats* stats_;
  double max_stamp_jump_s_;
  std::map<std::pair<Time, std::string>, SensorMessage> queue_;  ///< (stamp, stream): unique
  std::map<std::string, Time> last_stamp_by_stream_;
  HeldJump held_;
  Time newest_ = -std::numeric_limits<double>::infinity();
  Time last_popped_ = -std::numeric_limits<double>::infinity();
};

/** True when every numeric field of the payload is finite (points: see LidarScan handling). */
bool isFinite(const SensorPayload& payload);

/** True when finite values are also possible ones (fixes: |latitude| <= 90 deg). */
bool isInRange(const SensorPayload& payload);

}  // namespace ins_ndt_fdie
