/**
 * @brief Publishes the dynamic map of a pipeline (when it has a DynamicMap plugin), latched,
 * under the host's private namespace: `octomap_binary` and `octomap_full` (ins_ndt_fdie/Octomap,
 * octomap_msgs' wire format), `occupied_cells` (PointCloud2 of the occupied cell centres) and
 * `occupancy_grid` (nav_msgs/OccupancyGrid: the cells between min and max height relative to
 * the map's body at its newest epoch), and per inserted scan `registered_scan` (PointCloud2: the
 * scan deskewed, cropped and placed in the map at the followed solution's pose). Serves `save_map`
 * (ins_ndt_fdie/SaveMap): writes the maps into the requested folder, or <output_dir>/maps.
 * Reads the plugin through events only (map_events.h): its RegisteredScanEvents, and the
 * replies to the LocalMapRequest / SaveMapsRequest it delivers to the plugin.
 */
#pragma once

#include "messages.h"

#include <ins_ndt_fdie/map_events.h>
#include <ins_ndt_fdie/pipeline.h>

#include <ros/ros.h>

#include <functional>
#include <map>
#include <string>

namespace ins_ndt_fdie::ros_host {

struct MapPublisherOptions {
  double publish_period_s = 1.0;    ///< [s] of data time between two publications
  double grid_min_height_m = -0.3;  ///< [m] above the body origin (base_link)
  double grid_max_height_m = 2.0;   ///< [m]
  std::string output_dir;           ///< "" = save_map needs a directory
};

class MapPublisher : public mrpt::system::CObserver {
 public:
  /** @param running_pipeline the host's running pipeline (nullptr between a restart and the
   *  next message): the map is used only while it is the attached pipeline's. */
  MapPublisher(ros::NodeHandle& private_nh, MapPublisherOptions options,
               std::function<const Pipeline*()> running_pipeline);

  /** Follows the (last) DynamicMap of `pipeline` (none: publishes nothing, save_map answers
   *  false). */
  void attach(Pipeline& pipeline);
  /** The attached DynamicMap plugin while its pipeline runs, else nullptr. */
  PluginBase* map() const;
  /** Publishes the newest scan when it is new, and the maps when it is publish_period_s past
   *  their last publication (force: whenever a scan is newer). */
  void update(bool force = false);
  /** Messages published per resolved topic name. */
  const std::map<std::string, size_t>& counts() const { return counts_; }

 protected:
  /** Keeps the map's newest registered scan (and its body z: the occupancy grid's band). */
  void OnEvent(const mrpt::system::mrptEvent& e) override;

 private:
  bool onSaveMap(ins_ndt_fdie_msgs::SaveMap::Request& request,
                 ins_ndt_fdie_msgs::SaveMap::Response& response);
  template <class Message>
  void publish(ros::Publisher& p, const Message& m);

  ros::NodeHandle nh_;
  MapPublisherOptions options_;
  std::function<const Pipeline*()> running_pipeline_;
  const Pipeline* attached_ = nullptr;
  PluginBase* map_ = nullptr;
  std::shared_ptr<const RegisteredScanEvent> newest_scan_;
  double last_published_t_ = -1e300, last_scan_t_ = -1e300;
  ros::Publisher binary_, full_, cells_, grid_, scan_;
  ros::ServiceServer save_;
  std::map<std::string, size_t> counts_;
};

}  // namespace ins_ndt_fdie::ros_host
