/** @brief Plain-data events exchanged between plugins (mrpt::system::mrptEvent subclasses). */
#pragma once

#include <ins_ndt_fdie/types.h>
#include <mrpt/system/mrptEvent.h>

#include <memory>
#include <string>

namespace ins_ndt_fdie {

/**
 * Base of every event of this package: carries the data time stamp (not wall-clock). Events
 * can be copied through the base (clone), so that a pipeline can queue them: a plugin's output
 * is delivered after the handler that published it returns, which is what lets the pipeline
 * graph have cycles (see Pipeline).
 */
struct TimedEvent : public mrpt::system::mrptEvent {
  explicit TimedEvent(Time stamp) : stamp_s(stamp) {}
  virtual std::shared_ptr<const TimedEvent> clone() const = 0;
  Time stamp_s;
};

/** Implements clone() for an event type Self (CRTP). */
template <class Self>
struct EventOf : public TimedEvent {
  using TimedEvent::TimedEvent;
  std::shared_ptr<const TimedEvent> clone() const override {
    return std::make_shared<Self>(static_cast<const Self&>(*this));
  }
};

struct ImuEvent : public EventOf<ImuEvent> {
  explicit ImuEvent(const ImuSample& s) : EventOf(s.t), sample(s) {}
  ImuSample sample;
};

struct GnssFixEvent : public EventOf<GnssFixEvent> {
  explicit GnssFixEvent(const GnssFix& f) : EventOf(f.t), fix(f) {}
  GnssFix fix;
};

struct GnssVelocityEvent : public EventOf<GnssVelocityEvent> {
  explicit GnssVelocityEvent(const GnssVelocity& v) : EventOf(v.t), velocity(v) {}
  GnssVelocity velocity;
};

struct WheelSpeedEvent : public EventOf<WheelSpeedEvent> {
  explicit WheelSpeedEvent(const WheelSpeed& w) : EventOf(w.t), speed(w) {}
  WheelSpeed speed;
};

/** Scans are shared, never copied, between plugins. */
struct LidarScanEvent : public EventOf<LidarScanEvent> {
  explicit LidarScanEvent(std::shared_ptr<const LidarScan> s) : EventOf(s->t), scan(std::move(s)) {}
  std::shared_ptr<const LidarScan> scan;
};

/** Prior / filter state published by an estimator (e.g. the INS/GNSS filter). */
struct NavStateEvent : public EventOf<NavStateEvent> {
  NavStateEvent(const std::string& source_name, const NavState& s)
      : EventOf(s.t), source(source_name), state(s) {}
  std::string source;
  NavState state;
};

/** A solution epoch to be recorded and evaluated (one trajectory per `solution.solution`). */
struct NavSolutionEvent : public EventOf<NavSolutionEvent> {
  explicit NavSolutionEvent(const NavSolution& s) : EventOf(s.state.t), solution(s) {}
  NavSolution solution;
};

/** The result of one scan registration (NDT matcher -> arbitrator, recorder, CSV). */
struct ScanMatchEvent : public EventOf<ScanMatchEvent> {
  ScanMatchEvent(const std::string& source_name, const ScanMatch& m)
      : EventOf(m.t), source(source_name), match(m) {}
  std::string source;
  ScanMatch match;
};

/** The FDE's decision for one scan (arbitrator -> recorder, nodelets, CSV). */
struct FdieDecisionEvent : public EventOf<FdieDecisionEvent> {
  explicit FdieDecisionEvent(const FdieDecision& d) : EventOf(d.t), decision(d) {}
  FdieDecision decision;
};

/** Protection levels and alerts of one output epoch. */
struct IntegrityEvent : public EventOf<IntegrityEvent> {
  explicit IntegrityEvent(const IntegrityStatus& s) : EventOf(s.t), status(s) {}
  IntegrityStatus status;
};

/** Sent once after the last sensor event: offline solutions (e.g. RTS) are published then. */
struct EndOfDataEvent : public EventOf<EndOfDataEvent> {
  explicit EndOfDataEvent(Time last_stamp) : EventOf(last_stamp) {}
};

}  // namespace ins_ndt_fdie
