/** @brief Shared fixtures of the evaluation tests: text checks and synthetic trajectories. */
#pragma once

#include <ins_ndt_fdie/evaluation.h>

#include <gtest/gtest.h>
#include <GeographicLib/LocalCartesian.hpp>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace ins_ndt_fdie::evaluation_test {

/** gtest without gmock: a substring check that prints the whole text when it fails. */
inline ::testing::AssertionResult hasText(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << part << "' not found in:\n" << text;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Geodetic kOrigin{22.3012, 114.1790, 10.0};

/** The point at (east, north, up) in the local ENU frame at `around`, via GeographicLib itself. */
inline Geodetic offsetEnu(const Geodetic& around, double east_m, double north_m, double up_m) {
  const GeographicLib::LocalCartesian local(around.latitude_deg, around.longitude_deg,
                                            around.height_m);
  Geodetic g;
  local.Reverse(east_m, north_m, up_m, g.latitude_deg, g.longitude_deg, g.height_m);
  return g;
}

inline TrajectoryRecord makeRecord(double time_s, const Geodetic& position, double vel_east_mps,
                                   double vel_north_mps, double heading_deg) {
  TrajectoryRecord r;
  r.time_s = time_s;
  r.position = position;
  r.vel_east_mps = vel_east_mps;
  r.vel_north_mps = vel_north_mps;
  r.vel_up_mps = 0.0;
  r.roll_deg = r.pitch_deg = 0.0;
  r.heading_deg = heading_deg;
  return r;
}

/** 1 Hz reference driving at `speed_mps` toward `heading_deg` from kOrigin, epochs t = 0..n-1. */
inline Trajectory straightReference(size_t epochs, double speed_mps, double heading_deg) {
  const double rad = heading_deg * M_PI / 180.0;
  const double ve = speed_mps * std::sin(rad), vn = speed_mps * std::cos(rad);
  Trajectory reference;
  for (size_t i = 0; i < epochs; ++i) {
    const double t = static_cast<double>(i);
    reference.push_back(
        makeRecord(t, offsetEnu(kOrigin, ve * t, vn * t, 0.0), ve, vn, heading_deg));
  }
  return reference;
}

/** Estimate at the reference epochs, displaced by a constant offset in each epoch's own ENU. */
inline Trajectory offsetEstimate(const Trajectory& reference, double east_m, double north_m,
                                 double up_m) {
  Trajectory estimate;
  for (const TrajectoryRecord& r : reference)
    estimate.push_back(
        makeRecord(r.time_s, offsetEnu(r.position, east_m, north_m, up_m), kNaN, kNaN, kNaN));
  return estimate;
}

inline EpochError errorWithEast(double east_m) {
  EpochError e;
  e.east_m = east_m;
  return e;
}

}  // namespace ins_ndt_fdie::evaluation_test
