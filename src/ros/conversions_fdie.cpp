/** @brief FDIE results and plugin health <-> ROS messages (see conversions.h). */
#include "conversions.h"

#include <stdexcept>

namespace ins_ndt_fdie::ros_conversions {
namespace {

fdie::FdeChoice choiceFromString(const std::string& s) {
  if (s == ins_ndt_fdie_msgs::FdieDecision::CHOICE_INS_GNSS) return fdie::FdeChoice::kInsGnss;
  if (s == ins_ndt_fdie_msgs::FdieDecision::CHOICE_INS_GNSS_LIDAR) return fdie::FdeChoice::kInsGnssLidar;
  return fdie::FdeChoice::kNone;
}

std::string choiceToString(fdie::FdeChoice c) {
  switch (c) {
    case fdie::FdeChoice::kInsGnss: return ins_ndt_fdie_msgs::FdieDecision::CHOICE_INS_GNSS;
    case fdie::FdeChoice::kInsGnssLidar: return ins_ndt_fdie_msgs::FdieDecision::CHOICE_INS_GNSS_LIDAR;
    case fdie::FdeChoice::kNone: break;
  }
  return ins_ndt_fdie_msgs::FdieDecision::CHOICE_NONE;
}

uint8_t toRos(HealthLevel level) {
  switch (level) {
    case HealthLevel::kOk: return diagnostic_msgs::DiagnosticStatus::OK;
    case HealthLevel::kWarn: return diagnostic_msgs::DiagnosticStatus::WARN;
    case HealthLevel::kError: break;
  }
  return diagnostic_msgs::DiagnosticStatus::ERROR;
}

HealthLevel levelFromRos(uint8_t level) {
  if (level == diagnostic_msgs::DiagnosticStatus::OK) return HealthLevel::kOk;
  if (level == diagnostic_msgs::DiagnosticStatus::WARN) return HealthLevel::kWarn;
  return HealthLevel::kError;  // ERROR and STALE
}

}  // namespace

ins_ndt_fdie_msgs::IntegrityStatus toRos(const fdie::IntegrityStatus& s, const Frames& frames) {
  ins_ndt_fdie_msgs::IntegrityStatus m;
  m.header.stamp = toRosTime(s.t);
  m.header.frame_id = frames.map;
  m.solution = s.solution, m.available = s.available, m.reason = s.reason;
  m.horizontal_protection_level = s.horizontal_protection_level_m;
  m.vertical_protection_level = s.vertical_protection_level_m;
  m.horizontal_alert_limit = s.horizontal_alert_limit_m;
  m.vertical_alert_limit = s.vertical_alert_limit_m;
  m.horizontal_alert = s.horizontal_alert, m.vertical_alert = s.vertical_alert;
  return m;
}

fdie::IntegrityStatus fromRos(const ins_ndt_fdie_msgs::IntegrityStatus& m) {
  fdie::IntegrityStatus s;
  s.t = m.header.stamp.toSec();
  s.solution = m.solution, s.available = m.available, s.reason = m.reason;
  s.horizontal_protection_level_m = m.horizontal_protection_level;
  s.vertical_protection_level_m = m.vertical_protection_level;
  s.horizontal_alert_limit_m = m.horizontal_alert_limit;
  s.vertical_alert_limit_m = m.vertical_alert_limit;
  s.horizontal_alert = m.horizontal_alert, s.vertical_alert = m.vertical_alert;
  return s;
}

ins_ndt_fdie_msgs::FdiChannel toRos(const fdie::FdiChannel& c) {
  ins_ndt_fdie_msgs::FdiChannel m;
  m.branch = static_cast<uint8_t>(c.branch);  // the enum's order is the message's constants'
  m.reason = c.reason, m.detail = c.detail;
  m.reference = c.reference, m.ndt_value = c.ndt_value, m.prior_value = c.prior_value;
  m.output_value = c.output_value, m.ndt_change = c.ndt_change, m.prior_change = c.prior_change;
  m.average = c.average;
  return m;
}

fdie::FdiChannel fromRos(const ins_ndt_fdie_msgs::FdiChannel& m) {
  if (m.branch > ins_ndt_fdie_msgs::FdiChannel::BRANCH_REJECTED)
    throw std::invalid_argument("FdiChannel: unknown branch " + std::to_string(m.branch));
  fdie::FdiChannel c;
  c.branch = static_cast<fdie::FdiBranch>(m.branch);
  c.reason = m.reason, c.detail = m.detail;
  c.reference = m.reference, c.ndt_value = m.ndt_value, c.prior_value = m.prior_value;
  c.output_value = m.output_value, c.ndt_change = m.ndt_change, c.prior_change = m.prior_change;
  c.average = m.average;
  return c;
}

ins_ndt_fdie_msgs::FdieDecision toRos(const fdie::OdometryFdeResult& r, const Frames& frames,
                                 const fdie::MappingFdiResult* mapping) {
  ins_ndt_fdie_msgs::FdieDecision m;
  m.header.stamp = toRosTime(r.t);
  m.header.frame_id = frames.map;
  m.choice = choiceToString(r.choice);
  m.reason = r.reason, m.detail = r.detail;
  m.ndt_health = r.ndt_health, m.ins_health = r.ins_health;
  m.test_performed = r.test_performed;
  m.test_statistic = r.test_statistic, m.test_threshold = r.test_threshold;
  m.test_dof = r.test_dof;
  for (int i = 0; i < 6; ++i) m.difference[i] = r.difference[i];
  m.solution = toRos(r.solution, m.choice, frames);
  m.integrity = toRos(r.integrity, frames);
  m.mapping_fdi = mapping != nullptr;
  if (mapping) m.height = toRos(mapping->height), m.roll = toRos(mapping->roll);
  return m;
}

fdie::OdometryFdeResult fromRos(const ins_ndt_fdie_msgs::FdieDecision& m) {
  fdie::OdometryFdeResult r;
  r.t = m.header.stamp.toSec();
  r.choice = choiceFromString(m.choice);
  r.reason = m.reason, r.detail = m.detail;
  r.ndt_health = m.ndt_health, r.ins_health = m.ins_health;
  r.test_performed = m.test_performed;
  r.test_statistic = m.test_statistic, r.test_threshold = m.test_threshold;
  r.test_dof = m.test_dof;
  for (int i = 0; i < 6; ++i) r.difference[i] = m.difference[i];
  r.solution = fromRos(m.solution);
  r.integrity = fromRos(m.integrity);
  return r;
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
