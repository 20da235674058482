/** @brief Shared fixtures of the simulator output tests: scenario paths, small scenarios. */
#pragma once

#include <bag_writer.h>
#include <sim_source.h>
#include "test_paths.h"

#include <ins_ndt_fdie/bag_source.h>
#include <ins_ndt_fdie/geodesy.h>
#include <ins_ndt_fdie/trajectory.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

namespace ins_ndt_fdie::sim_test {

using namespace ins_ndt_fdie::sim;
namespace fs = std::filesystem;

inline std::string scenarioPath(const std::string& name) {
  return test::sourceDir() + "/launch_cfg/scenarios/" + name + ".yaml";
}

inline fs::path scratchDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ins_ndt_fdie_sim_outputs_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/** Only the GNSS streams (fast: no LiDAR ray casting). */
inline SimSourceOptions gnssOnly() {
  SimSourceOptions o;
  o.imu_topic = o.lidar_topic = "";
  o.emit_no_fix = true;
  return o;
}

/** Runs the program; returns its exit code. */
inline int runProgram(const std::string& arguments, const fs::path& log) {
  const std::string command =
      test::programPath() + " " + arguments + " > " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/** `sim --scenario smoke.yaml` once for all SimCommand tests. */
inline const fs::path& smokeOutputs() {
  static const fs::path dir = [] {
    const fs::path d = scratchDir("smoke_sim");
    const int code = runProgram("sim --scenario " + scenarioPath("smoke") + " --out " + d.string(),
                                d / "sim.log");
    EXPECT_EQ(code, 0) << std::ifstream((d / "sim.log").string()).rdbuf();
    return d;
  }();
  return dir;
}

inline World wallsWorld() {
  World w;
  w.include({-100, -100});
  w.include({100, 100});
  return w;
}

inline SatelliteDirection satellite(double azimuth_deg, double elevation_deg) {
  SatelliteDirection s;
  s.azimuth_deg = azimuth_deg;
  s.elevation_deg = elevation_deg;
  return s;
}

}  // namespace ins_ndt_fdie::sim_test
