/**
 * @brief What a map plugin (DynamicMap) gives its hosts: RegisteredScanEvent, a pipeline event
 * per inserted scan, and two requests a host delivers to the plugin (PluginBase::deliver) for
 * the outputs that are too costly to build per scan: the local map (LocalMapRequest) and the
 * map files (SaveMapsRequest). The plugin answers a request in its reply, synchronously; a
 * request is not a pipeline event (it belongs to no input's cascade), so nothing else sees it.
 */
#pragma once

#include <ins_ndt_fdie/events.h>
#include <ins_ndt_fdie/map_types.h>

#include <Eigen/Geometry>

#include <memory>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/** A scan a map plugin inserted: deskewed, cropped, in the map frame at the solution's pose. */
struct RegisteredScanEvent : public EventOf<RegisteredScanEvent> {
  RegisteredScanEvent(Time t, std::string solution_name, std::string frame,
                      const Eigen::Isometry3d& body,
                      std::shared_ptr<const std::vector<Eigen::Vector3f>> points)
      : EventOf(t),
        solution(std::move(solution_name)),
        frame_id(std::move(frame)),
        body_in_map(body),
        points_in_map(std::move(points)) {}
  std::string solution;                                           ///< whose pose placed the scan
  std::string frame_id;                                           ///< of the map
  Eigen::Isometry3d body_in_map = Eigen::Isometry3d::Identity();  ///< at the scan's stamp
  std::shared_ptr<const std::vector<Eigen::Vector3f>> points_in_map;  ///< shared, never copied
};

/** The local map at the newest inserted scan, as a host publishes it. */
struct LocalMapSnapshot {
  bool answered = false;  ///< false: the plugin has no local map (yet)
  Time stamp_s = 0.0;
  std::string frame_id;
  OctomapBytes binary, full;                    ///< OcTree::writeBinaryData / writeData
  std::vector<Eigen::Vector3f> occupied_cells;  ///< cell centres in the map frame
  /** The cells with centre z in [grid_min_z_m, grid_max_z_m] of the request. */
  TopView top_view;
};

/** Asks a map plugin for its local map (LocalMapSnapshot) and a top view of a height band. */
struct LocalMapRequest : public mrpt::system::mrptEvent {
  LocalMapRequest(double min_z_m, double max_z_m) : grid_min_z_m(min_z_m), grid_max_z_m(max_z_m) {}
  double grid_min_z_m, grid_max_z_m;  ///< [m] in the map frame
  std::shared_ptr<LocalMapSnapshot> reply = std::make_shared<LocalMapSnapshot>();
};

/** What a map plugin did with a SaveMapsRequest. */
struct SavedMaps {
  bool answered = false;  ///< false: no plugin took the request
  std::vector<std::string> files;
  std::string error;  ///< "" on success: the maps stay in memory either way
};

/** Asks a map plugin to write its maps into `directory` (created if missing). */
struct SaveMapsRequest : public mrpt::system::mrptEvent {
  explicit SaveMapsRequest(std::string dir) : directory(std::move(dir)) {}
  std::string directory;
  std::shared_ptr<SavedMaps> reply = std::make_shared<SavedMaps>();
};

}  // namespace ins_ndt_fdie
