/** @brief DynamicMap plugin: the sliding-window local OctoMap and the drive map (paper Fig. 10). */
#pragma once

#include <ins_ndt_fdie/map_events.h>
#include <ins_ndt_fdie/plugin_base.h>

#include "dynamic_map_params.h"
#include "map_export.h"
#include "occupancy_grid.h"
#include "solution_track.h"

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/** Per-scan cost and size of the local map (bench and health). */
struct MapUpdateTiming {
  Time t = 0.0;
  double prepare_ms = 0.0;    ///< deskew, region of interest, georeferencing
  double local_ms = 0.0;      ///< local-map insertion (rays + updates), wall time
  double local_cpu_ms = 0.0;  ///< the same in CPU time of the thread (robust to other jobs)
  double forget_ms = 0.0;     ///< radius / window / decay forgetting (when it ran)
  size_t points = 0, free_updates = 0, local_cells = 0, local_bytes = 0;
};

/**
 * Observes LiDAR scans and NavSolutions. Each scan, once the followed solution covers its
 * sweep, is deskewed with that solution's motion, cropped (own body, min/max range) and
 * georeferenced from the sensor origin at the scan's pose (lever arm and boresight), then cast
 * into the local map (rays clear free space, occupancy clamps, cells decay and are forgotten
 * beyond the radius / window) and into the drive map, which is built from the drive solution
 * (e.g. the RTS smoother's, known at the end of data) and written to <output>/maps/ at the end
 * of data. Scans the solution has no pose for, empty scans and scans without finite points
 * are counted skips. Hosts see the plugin through events only (map_events.h): it publishes a
 * RegisteredScanEvent per inserted scan and answers a LocalMapRequest (the local map's bytes,
 * cells and top view) and a SaveMapsRequest (saveMaps()) delivered to it.
 */
class DynamicMap : public PluginBase {
  DEFINE_MRPT_OBJECT(DynamicMap, ins_ndt_fdie)

 public:
  void initialize(const mrpt::containers::yaml& params, const PipelineContext& context) override;
  HealthReport health() const override;
  mrpt::containers::yaml defaultParams() const override;
  const DynamicMapParams& params() const { return params_; }

  /** The local map as octomap_msgs/Octomap carries it (binary or full), at the newest scan. */
  OctomapBytes localMapBytes(bool binary) const;
  std::vector<Eigen::Vector3f> localOccupiedCells() const;
  /** 2D projection of the local map between min_z_m and max_z_m (nav_msgs/OccupancyGrid). */
  TopView localTopView(double min_z_m, double max_z_m) const;
  const OccupancyGrid& localMap() const { return *local_; }
  /** The drive map; scans still waiting for the drive solution are inserted first. */
  const OccupancyGrid& driveMap();
  Time newestScanTime() const { return newest_scan_t_; }
  /** The newest inserted scan, deskewed and cropped, in the map frame (at newestScanTime()). */
  const std::vector<Eigen::Vector3f>& newestScanInMap() const { return *newest_scan_in_map_; }
  /**
   * Writes dir/<stem>.bt/.ot/.pcd/_top.png (drive map) and dir/<stem>_local.bt; returns the
   * paths. Throws std::runtime_error naming the path that could not be written; the maps stay
   * in memory (a later call may write them elsewhere).
   */
  std::vector<std::string> saveMaps(const std::string& dir);
  const std::vector<MapUpdateTiming>& timings() const { return timings_; }
  /** The sensor pose (map frame) and stamp of every scan in the drive map, in insertion order
   *  (the bench compares them with the truth). */
  const std::vector<std::pair<Time, Eigen::Isometry3d>>& driveSensorPoses() const {
    return drive_sensor_poses_;
  }
  size_t peakLocalMapBytes() const { return peak_local_bytes_; }

 protected:
  /** The hosts' requests (map_events.h), then the pipeline's events. */
  void OnEvent(const mrpt::system::mrptEvent& e) override;
  void onLidarScan(const LidarScanEvent& e) override;
  void onNavSolution(const NavSolutionEvent& e) override;
  void onEndOfData(const EndOfDataEvent& e) override;

 private:
  /** A scan kept until the drive solution is known: sensor-frame points at drive resolution. */
  struct HeldScan {
    Time t;
    Eigen::Isometry3d body_in_map;  ///< from the local map's solution (the fallback)
    std::vector<Eigen::Vector3f> points_sensor;
  };
  void processReadyScans(bool flush);
  void processScan(const LidarScan& scan);
  /** Deskewed, cropped sensor-frame points of a scan at `body` (empty: counted skip). */
  std::vector<Eigen::Vector3f> preparePoints(const LidarScan& scan);
  void insertIntoLocalMap(const std::vector<Eigen::Vector3f>& points_sensor,
                          const Eigen::Isometry3d& sensor_in_map, Time t, MapUpdateTiming& timing);
  void insertIntoDriveMap(const std::vector<Eigen::Vector3f>& points_sensor,
                          const Eigen::Isometry3d& sensor_in_map, Time t);
  void insertHeldScans();
  void answer(const LocalMapRequest& request) const;
  void answer(const SaveMapsRequest& request);
  std::string fileStem() const;

  DynamicMapParams params_;
  PipelineContext context_;
  std::string solution_;  ///< resolved local-map solution
  Eigen::Isometry3d sensor_in_body_ = Eigen::Isometry3d::Identity();
  SolutionTrack track_{30.0};
  SolutionTrack drive_track_;
  SolutionTrack local_history_;  ///< the local map's solution, whole, when a drive solution waits
  std::unique_ptr<OccupancyGrid> local_, drive_;
  std::deque<std::shared_ptr<const LidarScan>> pending_;
  std::vector<HeldScan> held_;
  std::vector<MapUpdateTiming> timings_;
  std::vector<std::pair<Time, Eigen::Isometry3d>> drive_sensor_poses_;
  std::shared_ptr<const std::vector<Eigen::Vector3f>> newest_scan_in_map_ =
      std::make_shared<std::vector<Eigen::Vector3f>>();
  std::deque<Time> local_scan_times_;  ///< of the last max_scans scans in the local map
  Time newest_scan_t_ = 0.0, last_forget_t_ = -1e300;
  size_t peak_local_bytes_ = 0;
  size_t scans_in_ = 0, scans_inserted_ = 0, scans_not_accepted_ = 0, scans_empty_ = 0;
  size_t scans_dropped_waiting_ = 0, scans_not_deskewed_ = 0, epochs_not_finite_ = 0;
  size_t points_not_finite_ = 0, points_outside_ = 0, drive_scans_fallback_ = 0;
  size_t export_failures_ = 0;
  std::string last_export_error_;
  std::vector<std::string> last_export_paths_;
};

}  // namespace ins_ndt_fdie
