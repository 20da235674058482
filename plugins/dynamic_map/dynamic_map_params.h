/** @brief Parameters of the DynamicMap plugin (defaults here only;
 * launch_cfg/params/dynamic_map.yaml equals them). */
#pragma once

#include "occupancy_grid.h"

#include <string>
#include <vector>

namespace ins_ndt_fdie {

/** Sensor model and resolution of one map. */
struct OccupancyMapParams {
  double resolution_m = 0.2;
  double hit_probability = 0.7;   ///< of an endpoint (OctoMap's default)
  double miss_probability = 0.4;  ///< of a cell a ray passed through
  double clamp_min_probability = 0.12;
  double clamp_max_probability = 0.97;
  /**
   * A ray stops after this many cells in a row that earlier rays of the scan cleared (it joined
   * their bundle, see OccupancyGrid); 0: every ray runs to the sensor. Stopping early saves
   * ray steps but skips the same cells every scan, so cells a moving object left behind
   * can stay occupied; 0 keeps the map exact.
   */
  int stop_after_cleared_cells = 0;
  /** [m] Rays to endpoints this far below the sensor keep the endpoint's height layer next to
   *  the endpoint (OccupancyModel::protect_grazed_layer_min_drop_m): grazing rays would erase
   *  the ground. < 0: off. */
  double protect_grazed_layer_min_drop_m = 1.2;

  template <class V>
  void visit(V& v) {
    v.number("resolution_m", resolution_m, 0.01, 10.0);
    v.number("hit_probability", hit_probability, 0.5, 1.0);
    v.number("miss_probability", miss_probability, 0.0, 0.5);
    v.number("clamp_min_probability", clamp_min_probability, 0.0, 0.5);
    v.number("clamp_max_probability", clamp_max_probability, 0.5, 1.0);
    v.integer("stop_after_cleared_cells", stop_after_cleared_cells, 0, 1000);
    v.number("protect_grazed_layer_min_drop_m", protect_grazed_layer_min_drop_m, -1.0, 100.0);
  }
  /** The log-odds model (decay 0). */
  OccupancyModel model() const;
};

/** The local map for planners: a window around the vehicle. */
struct LocalMapParams {
  /** Clamped at 0.88 (log-odds 2): with the decay below, an occupied cell not observed again
   *  is unknown after 2 s, and one seen free again is free after 5 rays through it. */
  OccupancyMapParams map{0.2, 0.7, 0.4, 0.12, 0.88};
  double radius_m = 40.0;  ///< [m] cells farther (x-y) from the vehicle are dropped
  int max_scans = 0;       ///< cells not observed in the last max_scans scans are dropped (0: off)
  /** [1/s] log-odds lost per second by a cell not observed again (toward unknown): the larger,
   *  the sooner the cells of a moving object that no later ray saw through are forgotten. */
  double decay_log_odds_per_s = 1.0;
  double forget_interval_s = 1.0;  ///< [s] how often radius, window and decay forgetting run

  template <class V>
  void visit(V& v) {
    v.section("map", map);
    v.number("radius_m", radius_m, 1.0, 1000.0);
    v.integer("max_scans", max_scans, 0, 100000);
    v.number("decay_log_odds_per_s", decay_log_odds_per_s, 0.0, 100.0);
    v.number("forget_interval_s", forget_interval_s, 0.0, 60.0);
  }
};

/** The map of the whole drive (paper Fig. 10), exported at the end of data. */
struct DriveMapParams {
  bool enabled = true;
  OccupancyMapParams map{0.4};
  /** NavSolution for the drive map's poses, e.g. rts; "" = the local map's solution. Scans
   *  wait for it in memory (their points at map.resolution_m) until the end of data. */
  std::string solution = "";
  /** [s] Between two epochs of the drive solution at most this far apart, a scan's pose is the
   *  local map's solution at the scan corrected by the drive solution's correction of it,
   *  interpolated (an RTS smoother has epochs at the filter's updates only, sparser than the
   *  scans). */
  double max_pose_gap_s = 1.0;
  std::string file_stem = "";  ///< maps/<file_stem>.bt ...; "" = the output folder's name

  template <class V>
  void visit(V& v) {
    v.boolean("enabled", enabled);
    v.section("map", map);
    v.text("solution", solution);
    v.number("max_pose_gap_s", max_pose_gap_s, 0.0, 60.0);
    v.text("file_stem", file_stem);
  }
};

struct DynamicMapParams {
  /** NavSolution whose poses place the scans ("" = the pipeline's primary solution). */
  std::string solution = "";
  /** [s] A scan's pose is interpolated between two epochs at most this far apart: a scan the
   *  solution left out (the FDE accepted no pose for it) is not inserted (counted). */
  double max_pose_gap_s = 0.15;
  double max_scan_wait_s = 1.0;  ///< [s] a scan waits at most this for poses past its sweep end
  int max_pending_scans = 50;    ///< more waiting scans: the oldest is dropped (counted)
  std::string frame_id = "map";  ///< frame of the published maps
  /** tf frames: a static transform base_frame <- lidar_frame in the data replaces the lever
   *  arm and boresight below (as NdtMatcher). */
  std::string base_frame = "base_link";
  std::string lidar_frame = "velodyne";
  std::vector<double> lever_arm_body_to_lidar_m = {0.0, 0.0, 1.8};
  std::vector<double> boresight_body_to_lidar_rpy_deg = {0.0, 0.0, 0.0};
  bool deskew = true;
  double min_range_m = 1.5;   ///< [m] closer returns hit the vehicle or its sensors
  double max_range_m = 40.0;  ///< [m] farther returns are not inserted (nor their rays)
  /** The vehicle's own body, a box in the sensor frame [m]; its points are not inserted. */
  std::vector<double> body_box_min_m = {-2.5, -1.1, -2.5};
  std::vector<double> body_box_max_m = {2.5, 1.1, 0.3};
  LocalMapParams local_map;
  DriveMapParams drive_map;

  template <class V>
  void visit(V& v) {
    v.text("solution", solution);
    v.number("max_pose_gap_s", max_pose_gap_s, 0.0, 10.0);
    v.number("max_scan_wait_s", max_scan_wait_s, 0.0, 10.0);
    v.integer("max_pending_scans", max_pending_scans, 1, 10000);
    v.text("frame_id", frame_id);
    v.text("base_frame", base_frame);
    v.text("lidar_frame", lidar_frame);
    v.vector("lever_arm_body_to_lidar_m", lever_arm_body_to_lidar_m, 3);
    v.vector("boresight_body_to_lidar_rpy_deg", boresight_body_to_lidar_rpy_deg, 3);
    v.boolean("deskew", deskew);
    v.number("min_range_m", min_range_m, 0.0, 500.0);
    v.number("max_range_m", max_range_m, 0.1, 500.0);
    v.vector("body_box_min_m", body_box_min_m, 3);
    v.vector("body_box_max_m", body_box_max_m, 3);
    v.section("local_map", local_map);
    v.section("drive_map", drive_map);
  }
  /** "" if consistent, else a message naming the keys. */
  std::string check() const;
};

}  // namespace ins_ndt_fdie
