/** @brief FDIE results and plugin health <-> ROS messages (see conversions.h). */
#include "conversions.h"

namespace ins_ndt_fdie::ros_conversions {
namespace {

uint8_t toRos(HealthLevel level) {
  switch (level) {
    case HealthLevel::kOk:
      return diagnostic_msgs::DiagnosticStatus::OK;
    case HealthLevel::kWarn:
      return diagnostic_msgs::DiagnosticStatus::WARN;
    case HealthLevel::kError:
      break;
  }
  return diagnostic_msgs::DiagnosticStatus::ERROR;
}

HealthLevel levelFromRos(uint8_t level) {
  if (level == diagnostic_msgs::DiagnosticStatus::OK) return HealthLevel::kOk;
  if (level == diagnostic_msgs::DiagnosticStatus::WARN) return HealthLevel::kWarn;
  return HealthLevel::kError;  // ERROR and STALE
}

}  // namespace

ins_ndt_fdie_msgs::IntegrityStatus toRos(const IntegrityStatus& s, const Frames& frames) {
  ins_ndt_fdie_msgs::IntegrityStatus m;
  m.header.stamp = toRosTime(s.t);
  m.header.frame_id = frames.map;
  m.solution = s.solution, m.available = s.available, m.reason = s.reason;
  m.horizontal_protection_level = s.horizontal_protection_level_m;
  m.vertical_protection_level = s.vertical_protection_level_m;
  m.lateral_protection_level = s.lateral_protection_level_m;
  m.longitudinal_protection_level = s.longitudinal_protection_level_m;
  m.horizontal_alert_limit = s.horizontal_alert_limit_m;
  m.vertical_alert_limit = s.vertical_alert_limit_m;
  m.lateral_alert_limit = s.lateral_alert_limit_m;
  m.longitudinal_alert_limit = s.longitudinal_alert_limit_m;
  m.horizontal_alert = s.horizontal_alert, m.vertical_alert = s.vertical_alert;
  return m;
}

IntegrityStatus fromRos(const ins_ndt_fdie_msgs::IntegrityStatus& m) {
  IntegrityStatus s;
  s.t = m.header.stamp.toSec();
  s.solution = m.solution, s.available = m.available, s.reason = m.reason;
  s.horizontal_protection_level_m = m.horizontal_protection_level;
  s.vertical_protection_level_m = m.vertical_protection_level;
  s.lateral_protection_level_m = m.lateral_protection_level;
  s.longitudinal_protection_level_m = m.longitudinal_protection_level;
  s.horizontal_alert_limit_m = m.horizontal_alert_limit;
  s.vertical_alert_limit_m = m.vertical_alert_limit;
  s.lateral_alert_limit_m = m.lateral_alert_limit;
  s.longitudinal_alert_limit_m = m.longitudinal_alert_limit;
  s.horizontal_alert = m.horizontal_alert, s.vertical_alert = m.vertical_alert;
  return s;
}

ins_ndt_fdie_msgs::FdieDecision toRos(const FdieDecision& d, const Frames& frames) {
  ins_ndt_fdie_msgs::FdieDecision m;
  m.header.stamp = toRosTime(d.t);
  m.header.frame_id = frames.map;
  m.solution = d.solution, m.choice = d.choice, m.reason = d.reason, m.detail = d.detail;
  m.ndt_health = d.ndt_health;
  m.test_performed = d.test_performed;
  m.test_statistic = d.test_statistic, m.test_threshold = d.test_threshold;
  m.test_dof = d.test_dof;
  m.fdi_height_branch = d.fdi_height_branch, m.fdi_roll_branch = d.fdi_roll_branch;
  m.fed_back = d.fed_back;
  return m;
}

FdieDecision fromRos(const ins_ndt_fdie_msgs::FdieDecision& m) {
  FdieDecision d;
  d.t = m.header.stamp.toSec();
  d.solution = m.solution, d.choice = m.choice, d.reason = m.reason, d.detail = m.detail;
  d.ndt_health = m.ndt_health;
  d.test_performed = m.test_performed;
  d.test_statistic = m.test_statistic, d.test_threshold = m.test_threshold;
  d.test_dof = m.test_dof;
  d.fdi_height_branch = m.fdi_height_branch, d.fdi_roll_branch = m.fdi_roll_branch;
  d.fed_back = m.fed_back;
  return d;
}

diagnostic_msgs::DiagnosticStatus toRos(const HealthReport& h, const std::string& name,
                                        const std::string& hardware_id) {
  diagnostic_msgs::DiagnosticStatus m;
  m.level = toRos(h.level);
  m.name = name, m.message = h.reason, m.hardware_id = hardware_id;
  for (const auto& [key, value] : h.values) {
    diagnostic_msgs::KeyValue kv;
    kv.key = key, kv.value = value;
    m.values.push_back(kv);
  }
  return m;
}

HealthReport fromRos(const diagnostic_msgs::DiagnosticStatus& m) {
  HealthReport h;
  h.level = levelFromRos(m.level);
  h.reason = m.message;
  for (const auto& kv : m.values) h.values[kv.key] = kv.value;
  return h;
}

}  // namespace ins_ndt_fdie::ros_conversions
