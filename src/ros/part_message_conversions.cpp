/** @brief PartMessage <-> PipelineEvent (see part_message_conversions.h). */
#include "part_message_conversions.h"

#include <ins_ndt_fdie/map_events.h>
#include <ins_ndt_fdie/gnss_lockout_event.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace ins_ndt_fdie::ros_conversions {
namespace {

using Msg = ins_ndt_fdie_msgs::PipelineEvent;

/** [R | t] row major, exactly. */
std::vector<double> exactly(const Eigen::Isometry3d& pose) {
  std::vector<double> out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) out.push_back(pose.matrix()(r, c));
  return out;
}

Eigen::Isometry3d exactly(const std::vector<double>& values, const char* field) {
  if (values.size() != 12)
    throw std::invalid_argument(std::string("PipelineEvent: ") + field + " has " +
                                std::to_string(values.size()) + " values, not 12");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) pose.matrix()(r, c) = values[r * 4 + c];
  return pose;
}

/** The event's payload into m (kind and one message); false for a type without a kind. */
bool writeEvent(const TimedEvent& e, const Frames& frames, Msg& m) {
  if (auto* s = e.getAs<NavStateEvent>()) {
    m.kind = Msg::KIND_NAV_STATE;
    m.nav_state.push_back(toRos(s->state, s->source, frames));
  } else if (auto* s = e.getAs<NavSolutionEvent>()) {
    m.kind = Msg::KIND_NAV_SOLUTION;
    m.nav_state.push_back(toRos(s->solution.state, s->solution.solution, frames));
    m.has_velocity = s->solution.has_velocity, m.has_attitude = s->solution.has_attitude;
  } else if (auto* s = e.getAs<ScanMatchEvent>()) {
    m.kind = Msg::KIND_SCAN_MATCH;
    m.scan_match.push_back(toRos(s->match, s->source, frames));
    m.body_in_map = exactly(s->match.body_in_map);
    m.prior_body_in_map = exactly(s->match.prior_body_in_map);
  } else if (auto* d = e.getAs<FdieDecisionEvent>()) {
    m.kind = Msg::KIND_FDIE_DECISION;
    m.fdie_decision.push_back(toRos(d->decision, frames));
  } else if (auto* i = e.getAs<IntegrityEvent>()) {
    m.kind = Msg::KIND_INTEGRITY;
    m.integrity.push_back(toRos(i->status, frames));
  } else if (auto* r = e.getAs<RegisteredScanEvent>()) {
    m.kind = Msg::KIND_REGISTERED_SCAN;
    m.map_solution = r->solution, m.map_frame = r->frame_id;
    m.body_in_map = exactly(r->body_in_map);
    for (const Eigen::Vector3f& p : *r->points_in_map)
      m.map_points.insert(m.map_points.end(), p.data(), p.data() + 3);
  } else if (auto* l = e.getAs<GnssLockoutEvent>()) {
    m.kind = Msg::KIND_GNSS_LOCKOUT;  // the source is the message's plugin
    m.lockout_started = l->started, m.lockout_kind = l->kind;
  } else {
    return false;
  }
  return true;
}

template <class Array>
const typename Array::value_type& only(const Array& a, const char* field) {
  if (a.size() != 1)
    throw std::invalid_argument(std::string("PipelineEvent: ") + field + " has " +
                                std::to_string(a.size()) + " entries, not 1");
  return a.front();
}

std::shared_ptr<const TimedEvent> readEvent(const Msg& m) {
  const Time t = m.stamp_s;
  switch (m.kind) {
    case Msg::KIND_NAV_STATE: {
      NavState s = fromRos(only(m.nav_state, "nav_state"));
      s.t = t;
      return std::make_shared<NavStateEvent>(m.nav_state.front().source, s);
    }
    case Msg::KIND_NAV_SOLUTION: {
      NavSolution s;
      s.solution = only(m.nav_state, "nav_state").source;
      s.state = fromRos(m.nav_state.front());
      s.state.t = t;
      s.has_velocity = m.has_velocity, s.has_attitude = m.has_attitude;
      return std::make_shared<NavSolutionEvent>(s);
    }
    case Msg::KIND_SCAN_MATCH: {
      ScanMatch s = fromRos(only(m.scan_match, "scan_match"));
      s.t = t;
      s.body_in_map = exactly(m.body_in_map, "body_in_map");
      s.prior_body_in_map = exactly(m.prior_body_in_map, "prior_body_in_map");
      return std::make_shared<ScanMatchEvent>(m.scan_match.front().source, s);
    }
    case Msg::KIND_FDIE_DECISION: {
      FdieDecision d = fromRos(only(m.fdie_decision, "fdie_decision"));
      d.t = t;
      return std::make_shared<FdieDecisionEvent>(d);
    }
    case Msg::KIND_INTEGRITY: {
      IntegrityStatus s = fromRos(only(m.integrity, "integrity"));
      s.t = t;
      return std::make_shared<IntegrityEvent>(s);
    }
    case Msg::KIND_REGISTERED_SCAN: {
      if (m.map_points.size() % 3 != 0)
        throw std::invalid_argument("PipelineEvent: map_points has " +
                                    std::to_string(m.map_points.size()) + " values, not 3 a point");
      auto points = std::make_shared<std::vector<Eigen::Vector3f>>();
      for (size_t i = 0; i < m.map_points.size(); i += 3)
        points->emplace_back(m.map_points[i], m.map_points[i + 1], m.map_points[i + 2]);
      return std::make_shared<RegisteredScanEvent>(t, m.map_solution, m.map_frame,
                                                   exactly(m.body_in_map, "body_in_map"), points);
    }
    case Msg::KIND_GNSS_LOCKOUT:
      return std::make_shared<GnssLockoutEvent>(m.plugin, t, m.lockout_started, m.lockout_kind);
    default:
      throw std::invalid_argument("PipelineEvent: unknown kind " + std::to_string(m.kind));
  }
}

}  // namespace

Msg toRos(const PartMessage& p, const Frames& frames) {
  Msg m;
  m.header.frame_id = frames.map;
  m.plugin = p.plugin;
  m.cause_stamp = p.cause.stamp, m.cause_stream = p.cause.stream;
  m.path = p.path;
  m.finishing = p.finishing;
  m.generation = p.generation;
  if (p.datum) {
    m.datum_known = true;
    m.datum_latitude_deg = p.datum->latitude_deg, m.datum_longitude_deg = p.datum->longitude_deg;
    m.datum_height_m = p.datum->height_m;
  }
  m.kind = Msg::KIND_MARK;
  if (p.event) {
    if (!writeEvent(*p.event, frames, m))
      throw std::invalid_argument("plugin '" + p.plugin +
                                  "' published an event type that the "
                                  "split deployment does not carry between nodelets");
    m.stamp_s = p.event->stamp_s;
  } else if (std::isfinite(p.cause.stamp)) {
    m.stamp_s = p.cause.stamp;
  }
  m.header.stamp = toRosTime(std::isfinite(m.stamp_s) ? m.stamp_s : 0.0);
  return m;
}

PartMessage fromRos(const Msg& m) {
  PartMessage p;
  p.plugin = m.plugin;
  p.cause = {m.cause_stamp, m.cause_stream};
  p.path.assign(m.path.begin(), m.path.end());
  p.finishing = m.finishing;
  p.generation = m.generation;
  if (m.datum_known)
    p.datum = Geodetic{m.datum_latitude_deg, m.datum_longitude_deg, m.datum_height_m};
  if (m.kind != Msg::KIND_MARK) p.event = readEvent(m);
  return p;
}

}  // namespace ins_ndt_fdie::ros_conversions
