/** @brief DynamicMap outputs: the drive map at the end, map files, the ROS host's accessors,
 * health. */
#include "dynamic_map.h"

#include "scan_preprocessing.h"

#include <filesystem>

namespace ins_ndt_fdie {

void DynamicMap::insertHeldScans() {
  for (const HeldScan& held : held_) {
    std::optional<Eigen::Isometry3d> body = drive_track_.correcting(
        local_history_, held.t, params_.drive_map.max_pose_gap_s, params_.max_pose_gap_s);
    if (!body) body = drive_track_.at(held.t, params_.max_pose_gap_s);
    if (!body) {
      ++drive_scans_fallback_;
      body = held.body_in_map;
    }
    insertIntoDriveMap(held.points_sensor, sensorInMap(*body, sensor_in_body_), held.t);
  }
  if (drive_scans_fallback_ > 0)
    logFmt(mrpt::system::LVL_WARN, "%zu scans had no %s pose: in the drive map at their %s pose",
           drive_scans_fallback_, params_.drive_map.solution.c_str(), solution_.c_str());
  held_.clear();
}

const OccupancyGrid& DynamicMap::driveMap() {
  insertHeldScans();
  return *drive_;
}

std::string DynamicMap::fileStem() const {
  if (!params_.drive_map.file_stem.empty()) return params_.drive_map.file_stem;
  const std::string run =
      std::filesystem::path(context_.output_dir).lexically_normal().filename().string();
  return run.empty() || run == "." ? "drive_map" : run;
}

std::vector<std::string> DynamicMap::saveMaps(const std::string& dir) {
  std::vector<std::string> paths;
  if (params_.drive_map.enabled) paths = writeMapFiles(driveMap(), newest_scan_t_, dir, fileStem());
  const std::string local_path = (std::filesystem::path(dir) / (fileStem() + "_local.bt")).string();
  std::filesystem::create_directories(dir);
  if (!toOcTree(*local_, newest_scan_t_)->writeBinaryConst(local_path))
    throw std::runtime_error(local_path + ": cannot write");
  paths.push_back(local_path);
  return paths;
}

void DynamicMap::OnEvent(const mrpt::system::mrptEvent& e) {
  if (const auto* request = e.getAs<LocalMapRequest>()) return answer(*request);
  if (const auto* request = e.getAs<SaveMapsRequest>()) return answer(*request);
  PluginBase::OnEvent(e);
}

void DynamicMap::answer(const LocalMapRequest& request) const {
  if (local_->scansInserted() == 0) return;
  LocalMapSnapshot& reply = *request.reply;
  const std::unique_ptr<octomap::OcTree> tree = toOcTree(*local_, newest_scan_t_);
  for (OctomapBytes* bytes : {&reply.binary, &reply.full}) {
    *bytes = octomapBytes(*tree, /*binary=*/bytes == &reply.binary);
    bytes->frame_id = params_.frame_id;
    bytes->stamp_s = newest_scan_t_;
  }
  reply.occupied_cells = localOccupiedCells();
  reply.top_view = localTopView(request.grid_min_z_m, request.grid_max_z_m);
  reply.stamp_s = newest_scan_t_;
  reply.frame_id = params_.frame_id;
  reply.answered = true;
}

void DynamicMap::answer(const SaveMapsRequest& request) {
  SavedMaps& reply = *request.reply;
  reply.answered = true;
  try {
    reply.files = saveMaps(request.directory);
  } catch (const std::exception& error) {
    reply.error = error.what();
  }
}

OctomapBytes DynamicMap::localMapBytes(bool binary) const {
  OctomapBytes bytes = octomapBytes(*toOcTree(*local_, newest_scan_t_), binary);
  bytes.frame_id = params_.frame_id;
  bytes.stamp_s = newest_scan_t_;
  return bytes;
}

std::vector<Eigen::Vector3f> DynamicMap::localOccupiedCells() const {
  return occupiedCenters(*local_, newest_scan_t_);
}

TopView DynamicMap::localTopView(double min_z_m, double max_z_m) const {
  return topView(*local_, newest_scan_t_, min_z_m, max_z_m);
}

HealthReport DynamicMap::health() const {
  HealthReport h;
  h.values["solution"] = solution_;
  h.values["scans_in"] = std::to_string(scans_in_);
  h.values["scans_inserted"] = std::to_string(scans_inserted_);
  h.values["scans_not_accepted"] = std::to_string(scans_not_accepted_);
  h.values["scans_empty"] = std::to_string(scans_empty_);
  h.values["scans_dropped_waiting"] = std::to_string(scans_dropped_waiting_);
  h.values["scans_not_deskewed"] = std::to_string(scans_not_deskewed_);
  h.values["solution_epochs_not_finite"] = std::to_string(epochs_not_finite_);
  h.values["points_not_finite"] = std::to_string(points_not_finite_);
  h.values["points_outside_range_or_body"] = std::to_string(points_outside_);
  h.values["drive_scans_at_fallback_pose"] = std::to_string(drive_scans_fallback_);
  h.values["local_map_cells"] = std::to_string(local_->knownCells());
  h.values["local_map_peak_bytes"] = std::to_string(peak_local_bytes_);
  h.values["drive_map_cells"] = std::to_string(drive_->knownCells());
  if (!timings_.empty())
    h.values["last_local_update_ms"] = std::to_string(timings_.back().local_ms);
  if (export_failures_ > 0) {
    h.level = HealthLevel::kError;
    h.reason = "maps not written: " + last_export_error_;
  } else if (scans_in_ > 0 && scans_inserted_ == 0) {
    h.level = HealthLevel::kWarn;
    h.reason = "no scan inserted (no pose of solution '" + solution_ + "')";
  }
  return h;
}

}  // namespace ins_ndt_fdie
