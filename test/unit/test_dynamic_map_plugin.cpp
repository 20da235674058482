/** @brief The DynamicMap module: scans at a solution's poses, forgetting, drive map, bad input. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/plugin_loader.h>

#include "dynamic_map.h"

#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace ins_ndt_fdie {
namespace {

using mrpt::containers::yaml;
namespace fs = std::filesystem;

class Feeder : public mrpt::system::CObservable {
 public:
  void send(const mrpt::system::mrptEvent& e) const { publishEvent(e); }
};

/** The vehicle drives east along y = 0 at 10 m/s; the sensor is 1.8 m above the body. */
Eigen::Vector3d bodyAt(double t) { return {10.0 * t, 0.0, 0.0}; }

NavSolutionEvent epoch(const std::string& solution, double t, Eigen::Vector3d offset = {0, 0, 0}) {
  NavSolution s;
  s.solution = solution;
  s.state.t = t;
  s.state.position_enu_m = bodyAt(t) + offset;
  s.has_attitude = true;
  return NavSolutionEvent(s);
}

/** A wall at y = 8 m (map), x within 25 m of the vehicle, z 0..3 m, in the sensor frame. */
std::shared_ptr<LidarScan> wallScan(double t) {
  auto scan = std::make_shared<LidarScan>();
  scan->t = t;
  const Eigen::Vector3d sensor = bodyAt(t) + Eigen::Vector3d(0, 0, 1.8);
  for (double dx = -25.0; dx <= 25.0; dx += 0.1)
    for (double z = 0.05; z < 3.0; z += 0.2) {
      const double x = std::floor((sensor.x() + dx) * 10.0) / 10.0 + 0.05;  // fixed in the map
      LidarPoint p;
      p.x = float(x - sensor.x()), p.y = float(8.0 - sensor.y()), p.z = float(z - sensor.z());
      scan->points.push_back(p);
    }
  return scan;
}

struct Harness {
  std::shared_ptr<DynamicMap> map;
  Feeder feeder;
  explicit Harness(const std::string& params, PipelineContext context = {}) {
    auto plugin = createPlugin("ins_ndt_fdie::DynamicMap", "libins_ndt_fdie_dynamic_map.so");
    map = std::dynamic_pointer_cast<DynamicMap>(plugin);
    if (!map) throw std::runtime_error("not a DynamicMap");
    context.primary_solution = "fwd";
    map->initialize(yaml::FromText(params), context);
    map->observeBegin(feeder);
  }
  /** Scans every 0.1 s over [t0, t1) with the fwd solution's epochs at the scan times. */
  void drive(double t0, double t1) {
    for (double t = t0; t < t1 - 1e-9; t += 0.1) {
      feeder.send(epoch("fwd", t));
      feeder.send(LidarScanEvent(wallScan(t)));
    }
    feeder.send(epoch("fwd", t1));
  }
  std::string value(const std::string& key) const { return map->health().values.at(key); }
};

bool occupiedAt(const OccupancyGrid& grid, const Eigen::Vector3d& p, double t) {
  return grid.occupied(*grid.key(p), t);
}

TEST(DynamicMapPlugin, InsertsScansAtTheSolutionsPoseFromTheSensorOrigin) {
  Harness h("drive_map: {enabled: false}\n");
  h.drive(0.0, 1.0);
  EXPECT_EQ(h.value("scans_inserted"), "10");
  const OccupancyGrid& local = h.map->localMap();
  EXPECT_TRUE(occupiedAt(local, {5.05, 8.05, 1.0}, 1.0));
  EXPECT_FALSE(occupiedAt(local, {5.05, 4.05, 1.0}, 1.0));  // between the sensor and the wall
  EXPECT_LT(*local.logOdds(*local.key({5.05, 4.05, 1.0}), 1.0), 0.f);
}

TEST(DynamicMapPlugin, TheLocalMapForgetsWhatIsBeyondItsRadius) {
  Harness h(
      "local_map: {radius_m: 30.0, decay_log_odds_per_s: 0.0}\ndrive_map: {enabled: false}\n");
  h.drive(0.0, 6.0);  // to x = 60 m
  const size_t bytes_at_60m = h.map->localMap().memoryBytes();
  h.drive(6.0, 12.0);  // to x = 120 m
  const OccupancyGrid& local = h.map->localMap();
  EXPECT_FALSE(local.logOdds(*local.key({5.05, 8.05, 1.0}), 12.0).has_value());
  EXPECT_TRUE(occupiedAt(local, {115.05, 8.05, 1.0}, 12.0));
  // the known cells lie within the radius of a position of the last second (forgetting runs
  // once a second), plus a block
  size_t far = 0;
  local.forEachKnown(12.0, [&](const octomap::OcTreeKey& k, float) {
    far += std::abs(local.center(k).x() - 119.0) > 30.0 + 10.0 + 2.0;
  });
  EXPECT_EQ(far, 0u);
  // memory follows the window, not the drive
  EXPECT_LT(local.memoryBytes(), 1.3 * bytes_at_60m);
  EXPECT_GE(h.map->peakLocalMapBytes(), local.memoryBytes());
}

TEST(DynamicMapPlugin, ScansWithoutAnAcceptedPoseAreCountedAndNotInserted) {
  Harness h("drive_map: {enabled: false}\n");
  h.feeder.send(epoch("fwd", 0.0));
  h.feeder.send(LidarScanEvent(wallScan(0.0)));
  h.feeder.send(LidarScanEvent(wallScan(0.1)));  // the FDE published nothing for this scan
  h.feeder.send(LidarScanEvent(wallScan(0.2)));
  h.feeder.send(epoch("fwd", 0.2));
  h.feeder.send(epoch("other", 0.3));  // another solution's epochs are not used
  h.feeder.send(LidarScanEvent(wallScan(0.3)));
  h.feeder.send(epoch("fwd", 0.35));
  h.feeder.send(EndOfDataEvent(0.4));
  EXPECT_EQ(h.value("scans_inserted"), "3");
  EXPECT_EQ(h.value("scans_not_accepted"), "1");
}

TEST(DynamicMapPlugin, BadInputIsCountedAndSkipped) {
  Harness h("drive_map: {enabled: false}\n");
  h.feeder.send(epoch("fwd", 0.0));
  h.feeder.send(epoch("fwd", 0.05, {NAN, 0, 0}));  // a NaN pose
  auto scan = wallScan(0.0);
  scan->points[0].x = NAN;
  scan->points[1].z = INFINITY;
  h.feeder.send(LidarScanEvent(scan));
  auto empty = std::make_shared<LidarScan>();
  empty->t = 0.05;
  h.feeder.send(LidarScanEvent(empty));
  h.feeder.send(epoch("fwd", 0.1));
  h.feeder.send(EndOfDataEvent(0.1));
  EXPECT_EQ(h.value("solution_epochs_not_finite"), "1");
  EXPECT_EQ(h.value("points_not_finite"), "2");
  EXPECT_EQ(h.value("scans_empty"), "1");
  EXPECT_EQ(h.value("scans_inserted"), "1");
  EXPECT_TRUE(occupiedAt(h.map->localMap(), {5.05, 8.05, 1.0}, 0.1));
}

TEST(DynamicMapPlugin, OwnBodyPointsAndPointsBeyondMaxRangeAreNotInserted) {
  Harness h("max_range_m: 20.0\ndrive_map: {enabled: false}\n");
  auto scan = std::make_shared<LidarScan>();
  scan->t = 0.0;
  LidarPoint body, far, kept;
  body.x = 2.1f, body.y = 0.1f, body.z = -0.9f;  // on the bonnet (inside the body box)
  far.x = 30.1f, far.y = 0.1f, far.z = -0.9f;    // beyond 20 m
  kept.x = 10.1f, kept.y = 0.1f, kept.z = -1.1f;
  scan->points = {body, far, kept};
  h.feeder.send(epoch("fwd", 0.0));
  h.feeder.send(LidarScanEvent(scan));
  h.feeder.send(epoch("fwd", 0.1));
  const OccupancyGrid& local = h.map->localMap();
  EXPECT_TRUE(occupiedAt(local, {10.1, 0.1, 0.7}, 0.0));
  EXPECT_FALSE(local.logOdds(*local.key({2.1, 0.1, 0.9}), 0.0).has_value());
  EXPECT_FALSE(local.logOdds(*local.key({30.1, 0.1, 0.9}), 0.0).has_value());
  EXPECT_EQ(h.value("points_outside_range_or_body"), "2");
}

TEST(DynamicMapPlugin, TheDriveMapUsesTheDriveSolutionKnownAtTheEndAndIsWritten) {
  const fs::path out = fs::temp_directory_path() / "ins_ndt_fdie_dynamic_map_run";
  fs::remove_all(out);
  PipelineContext context;
  context.output_dir = out.string();
  Harness h("drive_map: {solution: rts}\n", context);
  h.drive(0.0, 1.0);
  for (double t = 0.0; t <= 1.0 + 1e-9; t += 0.1)  // the smoother's epochs, 1 m north
    h.feeder.send(epoch("rts", t, {0.0, 1.0, 0.0}));
  h.feeder.send(EndOfDataEvent(1.0));
  const fs::path bt = out / "maps" / "ins_ndt_fdie_dynamic_map_run.bt";
  ASSERT_TRUE(fs::exists(bt)) << h.map->health().reason;
  for (const char* suffix : {".ot", ".pcd", "_top.png", "_local.bt"})
    EXPECT_TRUE(fs::exists(out / "maps" / (std::string("ins_ndt_fdie_dynamic_map_run") + suffix)));
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(bt.string()));
  // the wall 8 m north of the forward poses is 9 m north of the rts poses
  const octomap::OcTreeNode* wall = tree.search(5.05, 9.05, 1.0);
  ASSERT_NE(wall, nullptr);
  EXPECT_TRUE(tree.isNodeOccupied(wall));
  EXPECT_EQ(h.value("drive_scans_at_fallback_pose"), "0");
}

TEST(DynamicMapPlugin, ScansBetweenSparseDriveEpochsGetTheInterpolatedCorrection) {
  // An RTS smoother has epochs at the filter's updates only: here every 0.5 s, its correction
  // of the forward solution growing from 1 m north to 2 m north. Every scan between them is
  // placed at its forward pose plus the interpolated correction, none at the forward pose.
  Harness h("drive_map: {solution: rts}\n");
  h.drive(0.0, 1.0);
  for (double t : {0.0, 0.5, 1.0}) h.feeder.send(epoch("rts", t, {0.0, 1.0 + t, 0.0}));
  h.feeder.send(EndOfDataEvent(1.0));
  h.map->driveMap();
  EXPECT_EQ(h.value("drive_scans_at_fallback_pose"), "0");
  const auto& poses = h.map->driveSensorPoses();
  ASSERT_EQ(poses.size(), 10u);
  for (const auto& [t, sensor] : poses) {
    EXPECT_NEAR(sensor.translation().x(), 10.0 * t, 1e-9) << t;
    EXPECT_NEAR(sensor.translation().y(), 1.0 + t, 1e-9) << t;
    EXPECT_NEAR(sensor.translation().z(), 1.8, 1e-9) << t;
  }
}

TEST(DynamicMapPlugin, AnUnwritableExportFolderIsAnErrorAndTheMapsAreKept) {
  const fs::path blocker = fs::temp_directory_path() / "ins_ndt_fdie_dynamic_map_blocker";
  fs::remove_all(blocker);
  std::ofstream(blocker.string()) << "a file, not a folder";
  PipelineContext context;
  context.output_dir = blocker.string();
  Harness h("", context);
  h.drive(0.0, 0.5);
  h.feeder.send(EndOfDataEvent(0.5));
  const HealthReport health = h.map->health();
  EXPECT_EQ(health.level, HealthLevel::kError);
  EXPECT_NE(health.reason.find(blocker.string()), std::string::npos) << health.reason;
  const fs::path elsewhere = fs::temp_directory_path() / "ins_ndt_fdie_dynamic_map_retry";
  fs::remove_all(elsewhere);
  const auto paths = h.map->saveMaps(elsewhere.string());
  for (const auto& p : paths) EXPECT_TRUE(fs::exists(p)) << p;
  EXPECT_TRUE(occupiedAt(h.map->driveMap(), {2.05, 8.05, 1.0}, 0.5));
}

TEST(DynamicMapPlugin, TheLocalMapAccessorsGiveOctomapBytesCellsAndAGrid) {
  Harness h("drive_map: {enabled: false}\nframe_id: odom\n");
  h.drive(0.0, 0.5);
  const OctomapBytes bytes = h.map->localMapBytes(true);
  EXPECT_EQ(bytes.frame_id, "odom");
  EXPECT_DOUBLE_EQ(bytes.resolution, 0.2);
  EXPECT_NEAR(bytes.stamp_s, 0.4, 1e-9);
  const auto tree = treeFromBytes(bytes);
  EXPECT_TRUE(tree->isNodeOccupied(tree->search(2.05, 8.05, 1.0)));
  EXPECT_GT(h.map->localOccupiedCells().size(), 100u);
  const TopView grid = h.map->localTopView(0.5, 2.0);
  ASSERT_GT(grid.width, 0);
  const int col = int((2.05 - grid.origin.x()) / grid.resolution);
  const int row = int((8.05 - grid.origin.y()) / grid.resolution);
  EXPECT_EQ(grid.occupancy[size_t(row) * grid.width + col], 100);
}

/** What a host sees of the plugin: its events. */
class EventLog : public mrpt::system::CObserver {
 public:
  std::vector<RegisteredScanEvent> scans;

 protected:
  void OnEvent(const mrpt::system::mrptEvent& e) override {
    if (auto* s = e.getAs<RegisteredScanEvent>()) scans.push_back(*s);
  }
};

TEST(DynamicMapPlugin, HostsGetTheMapsThroughEventsAndRequests) {
  Harness h("drive_map: {enabled: false}\nframe_id: odom\n");
  EventLog log;
  log.observeBegin(*h.map);
  const LocalMapRequest early(0.5, 2.0);
  h.map->deliver(early);
  EXPECT_FALSE(early.reply->answered);  // no scan yet
  h.drive(0.0, 0.5);
  ASSERT_EQ(log.scans.size(), 5u);
  const RegisteredScanEvent& newest = log.scans.back();
  EXPECT_NEAR(newest.stamp_s, 0.4, 1e-9);
  EXPECT_EQ(newest.solution, "fwd");
  EXPECT_EQ(newest.frame_id, "odom");
  EXPECT_NEAR(newest.body_in_map.translation().x(), 4.0, 1e-9);
  EXPECT_EQ(*newest.points_in_map, h.map->newestScanInMap());

  const LocalMapRequest request(0.5, 2.0);
  h.map->deliver(request);
  const LocalMapSnapshot& local = *request.reply;
  ASSERT_TRUE(local.answered);
  EXPECT_NEAR(local.stamp_s, 0.4, 1e-9);
  EXPECT_EQ(local.binary.data, h.map->localMapBytes(true).data);
  EXPECT_EQ(local.full.data, h.map->localMapBytes(false).data);
  EXPECT_EQ(local.full.frame_id, "odom");
  EXPECT_EQ(local.occupied_cells.size(), h.map->localOccupiedCells().size());
  EXPECT_EQ(local.top_view.occupancy, h.map->localTopView(0.5, 2.0).occupancy);

  const fs::path dir = fs::temp_directory_path() / "ins_ndt_fdie_dynamic_map_request";
  fs::remove_all(dir);
  const SaveMapsRequest save(dir.string());
  h.map->deliver(save);
  ASSERT_TRUE(save.reply->answered);
  EXPECT_EQ(save.reply->error, "");
  ASSERT_FALSE(save.reply->files.empty());
  for (const auto& p : save.reply->files) EXPECT_TRUE(fs::exists(p)) << p;
  const SaveMapsRequest unwritable("/proc/no_such_dir");
  h.map->deliver(unwritable);
  EXPECT_TRUE(unwritable.reply->answered);
  EXPECT_NE(unwritable.reply->error.find("/proc/no_such_dir"), std::string::npos)
      << unwritable.reply->error;
}

}  // namespace
}  // namespace ins_ndt_fdie
