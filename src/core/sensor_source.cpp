/** @brief Input hygiene shared by all sources: finiteness, counted skips, static transforms. */
#include <ins_ndt_fdie/sensor_source.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ins_ndt_fdie {
namespace {

template <class Matrix>
bool allFinite(const Matrix& m) {
  return m.allFinite();
}

struct StampVisitor {
  Time operator()(const ImuSample& s) const { return s.t; }
  Time operator()(const GnssFix& s) const { return s.t; }
  Time operator()(const GnssVelocity& s) const { return s.t; }
  Time operator()(const WheelSpeed& s) const { return s.t; }
  Time operator()(const std::shared_ptr<const LidarScan>& s) const { return s ? s->t : NAN; }
};

struct FiniteVisitor {
  bool operator()(const ImuSample& s) const {
    return std::isfinite(s.t) && allFinite(s.specific_force_mps2) &&
           allFinite(s.angular_rate_radps) &&
           (!s.has_orientation || allFinite(s.orientation.coeffs()));
  }
  bool operator()(const GnssFix& s) const {
    return std::isfinite(s.t) && std::isfinite(s.latitude_deg) && std::isfinite(s.longitude_deg) &&
           std::isfinite(s.height_m) && (!s.covariance_known || allFinite(s.covariance_enu_m2));
  }
  bool operator()(const GnssVelocity& s) const {
    return std::isfinite(s.t) && allFinite(s.velocity_enu_mps) &&
           (!s.covariance_known || allFinite(s.covariance_enu_m2ps2));
  }
  bool operator()(const WheelSpeed& s) const {
    return std::isfinite(s.t) && std::isfinite(s.speed_mps);
  }
  // Scans: non-finite points are dropped (and counted) by the decoder; the stamp must be finite.
  bool operator()(const std::shared_ptr<const LidarScan>& s) const {
    return s && std::isfinite(s->t);
  }
};

/** Values that are finite but impossible (a latitude beyond the pole). */
struct InRangeVisitor {
  bool operator()(const GnssFix& s) const {
    return std::abs(s.latitude_deg) <= 90.0 && std::abs(s.longitude_deg) <= 360.0;
  }
  template <class Payload>
  bool operator()(const Payload&) const {
    return true;
  }
};

}  // namespace

namespace {

/** The pose of `frame` in the root of its tree, and that root's name. */
std::pair<std::string, Eigen::Isometry3d> rootFromFrame(const std::vector<StaticTransform>& tree,
                                                        const std::string& frame) {
  Eigen::Isometry3d root_from_frame = Eigen::Isometry3d::Identity();
  std::string current = frame;
  for (size_t depth = 0; depth <= tree.size(); ++depth) {
    auto edge = std::find_if(tree.begin(), tree.end(),
                             [&current](const StaticTransform& t) { return t.child == current; });
    if (edge == tree.end()) return {current, root_from_frame};
    root_from_frame = edge->parent_from_child * root_from_frame;
    current = edge->parent;
  }
  return {"", root_from_frame};  // a cycle: no root
}

}  // namespace

std::optional<Eigen::Isometry3d> lookupStaticTransform(const std::vector<StaticTransform>& tree,
                                                       const std::string& parent,
                                                       const std::string& child) {
  const auto [parent_root, root_from_parent] = rootFromFrame(tree, parent);
  const auto [child_root, root_from_child] = rootFromFrame(tree, child);
  if (parent_root.empty() || parent_root != child_root) return std::nullopt;
  return root_from_parent.inverse() * root_from_child;
}

Time stampOf(const SensorPayload& payload) { return std::visit(StampVisitor{}, payload); }

bool isFinite(const SensorPayload& payload) { return std::visit(FiniteVisitor{}, payload); }

bool isInRange(const SensorPayload& payload) { return std::visit(InRangeVisitor{}, payload); }

const std::vector<std::string>& TopicMap::knownRoles() {
  static const std::vector<std::string> roles = {"imu", "gnss_fix", "gnss_velocity", "wheel_speed",
                                                 "lidar"};
  return roles;
}

size_t InputStats::accepted(const std::string& stream) const {
  auto it = accepted_.find(stream);
  return it == accepted_.end() ? 0 : it->second;
}

size_t InputStats::skipped(const std::string& stream, const std::string& reason) const {
  auto it = skipped_.find(stream + ": " + reason);
  return it == skipped_.end() ? 0 : it->second;
}

size_t InputStats::totalSkipped() const {
  size_t n = 0;
  for (const auto& [key, count] : skipped_) n += count;
  return n;
}

std::string InputStats::summary() const {
  std::ostringstream s;
  s << "input accepted:";
  for (const auto& [stream, count] : accepted_) s << "\n  " << stream << ": " << count;
  if (skipped_.empty()) {
    s << "\ninput skipped: none";
  } else {
    s << "\ninput skipped (" << totalSkipped() << "):";
    for (const auto& [key, count] : skipped_) s << "\n  " << key << ": " << count;
  }
  return s.str();
}

}  // namespace ins_ndt_fdie
