/** @brief TimeOrderingBuffer: per-stream stamp checks, clock-jump decisions, cross-stream order. */
#include <ins_ndt_fdie/sensor_source.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace ins_ndt_fdie {

TimeOrderingBuffer::TimeOrderingBuffer(double window_s, InputStats* stats, double max_stamp_jump_s)
    : window_s_(window_s), stats_(stats), max_stamp_jump_s_(max_stamp_jump_s) {}

void TimeOrderingBuffer::push(SensorMessage msg) {
  if (!isFinite(msg.payload)) {
    stats_->countSkip(msg.stream, skip_reason::kNonFinite);
    return;
  }
  if (!isInRange(msg.payload)) {
    stats_->countSkip(msg.stream, skip_reason::kOutOfRange);
    return;
  }
  const Time t = stampOf(msg.payload);
  if (!held_.messages.empty() && decideHeldJump(msg, t)) return;
  if (repeatsOrGoesBack(msg.stream, t)) return;
  if (t < last_popped_) {  // arrived later than the reorder window allows
    stats_->countSkip(msg.stream, skip_reason::kOutOfOrder);
    return;
  }
  if (std::isfinite(newest_) && t > newest_ + max_stamp_jump_s_) return hold(std::move(msg), t);
  accept(std::move(msg), t);
}

bool TimeOrderingBuffer::repeatsOrGoesBack(const std::string& stream, Time t) {
  auto last = last_stamp_by_stream_.find(stream);
  if (last == last_stamp_by_stream_.end() || t > last->second) return false;
  stats_->countSkip(
      stream, t == last->second ? skip_reason::kDuplicateStamp : skip_reason::kStampBackwards);
  return true;
}

bool TimeOrderingBuffer::decideHeldJump(SensorMessage& msg, Time t) {
  const bool at_new_time = t >= held_.first - max_stamp_jump_s_;
  if (msg.stream != held_.stream) {
    // Another clock at the new time confirms the jump; at the old time it contradicts it.
    if (at_new_time) {
      releaseHeld();
    } else {
      dropHeld();
    }
    return false;
  }
  if (!at_new_time) {  // the stream itself is back at the old time: the run was corrupt
    dropHeld();
    return false;
  }
  if (t <= held_.last) {
    stats_->countSkip(
        msg.stream, t == held_.last ? skip_reason::kDuplicateStamp : skip_reason::kStampBackwards);
    return true;
  }
  held_.messages.push_back(std::move(msg));
  held_.last = t;
  const bool only_stream = std::all_of(
      last_stamp_by_stream_.begin(), last_stamp_by_stream_.end(),
      [this](const auto& stream_and_stamp) { return stream_and_stamp.first == held_.stream; });
  // Consistently ahead and nobody contradicts: the other streams are silent, the jump is real.
  if (only_stream || held_.last - held_.first > 2.0 * max_stamp_jump_s_) releaseHeld();
  return true;
}

void TimeOrderingBuffer::hold(SensorMessage msg, Time t) {
  held_.stream = msg.stream;
  held_.first = held_.last = t;
  held_.messages.push_back(std::move(msg));
}

void TimeOrderingBuffer::releaseHeld() {
  std::vector<SensorMessage> messages = std::move(held_.messages);
  held_ = HeldJump{};
  for (SensorMessage& m : messages) {
    const Time t = stampOf(m.payload);
    accept(std::move(m), t);
  }
}

void TimeOrderingBuffer::dropHeld() {
  stats_->countSkip(held_.stream, skip_reason::kStampJump, held_.messages.size());
  held_ = HeldJump{};
}

void TimeOrderingBuffer::accept(SensorMessage msg, Time t) {
  last_stamp_by_stream_[msg.stream] = t;
  newest_ = std::max(newest_, t);
  auto key = std::make_pair(t, msg.stream);  // stream stamps strictly increase: keys are unique
  queue_.emplace(std::move(key), std::move(msg));
}

std::optional<SensorMessage> TimeOrderingBuffer::popReady() {
  if (queue_.empty() || queue_.begin()->first.first > newest_ - window_s_) return std::nullopt;
  return popAny();
}

std::optional<SensorMessage> TimeOrderingBuffer::popAny() {
  if (queue_.empty()) releaseHeld();  // the end of input: nothing contradicted the held run
  if (queue_.empty()) return std::nullopt;
  auto it = queue_.begin();
  last_popped_ = it->first.first;
  SensorMessage msg = std::move(it->second);
  queue_.erase(it);
  stats_->countAccepted(msg.stream);
  return msg;
}

}  // namespace ins_ndt_fdie
