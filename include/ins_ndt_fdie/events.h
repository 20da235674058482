/** @brief Plain-data events exchanged between plugins (mrpt::system::mrptEvent subclasses). */
#pragma once

#include <ins_ndt_fdie/types.h>
#include <mrpt/system/mrptEvent.h>

#include <memory>
#include <string>

namespace ins_ndt_fdie {

/** Base of every event of this package: carries the data time stamp (not wall-clock). */
struct TimedEvent : public mrpt::system::mrptEvent {
  explicit TimedEvent(Time stamp) : stamp_s(stamp) {}
  Time stamp_s;
};

struct ImuEvent : public TimedEvent {
  explicit ImuEvent(const ImuSample& s) : TimedEvent(s.t), sample(s) {}
  ImuSample sample;
};

struct GnssFixEvent : public TimedEvent {
  explicit GnssFixEvent(const GnssFix& f) : TimedEvent(f.t), fix(f) {}
  GnssFix fix;
};

struct GnssVelocityEvent : public TimedEvent {
  explicit GnssVelocityEvent(const GnssVelocity& v) : TimedEvent(v.t), velocity(v) {}
  GnssVelocity velocity;
};

struct WheelSpeedEvent : public TimedEvent {
  explicit WheelSpeedEvent(const WheelSpeed& w) : TimedEvent(w.t), speed(w) {}
  WheelSpeed speed;
};

/** Scans are shared, never copied, between plugins. */
struct LidarScanEvent : public TimedEvent {
  explicit LidarScanEvent(std::shared_ptr<const LidarScan> s) : TimedEvent(s->t), scan(std::move(s)) {}
  std::shared_ptr<const LidarScan> scan;
};

/** Prior / filter state published by an estimator (e.g. the INS/GNSS filter). */
struct NavStateEvent : public TimedEvent {
  NavStateEvent(const std::string& source_name, const NavState& s)
      : TimedEvent(s.t), source(source_name), state(s) {}
  std::string source;
  NavState state;
};

/** A solution epoch to be recorded and evaluated (one trajectory per `solution.solution`). */
struct NavSolutionEvent : public TimedEvent {
  explicit NavSolutionEvent(const NavSolution& s) : TimedEvent(s.state.t), solution(s) {}
  NavSolution solution;
};

/** The result of one scan registration (NDT matcher -> arbitrator, recorder, CSV). */
struct ScanMatchEvent : public TimedEvent {
  ScanMatchEvent(const std::string& source_name, const ScanMatch& m)
      : TimedEvent(m.t), source(source_name), match(m) {}
  std::string source;
  ScanMatch match;
};

/** Sent once after the last sensor event: offline solutions (e.g. RTS) are published then. */
struct EndOfDataEvent : public TimedEvent {
  explicit EndOfDataEvent(Time last_stamp) : TimedEvent(last_stamp) {}
};

}  // namespace ins_ndt_fdie
