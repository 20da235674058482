/** @brief The dynamic map's ROS outputs (see map_publisher.h). */
#include "map_publisher.h"

#include "map_conversions.h"

#include <filesystem>

namespace ins_ndt_fdie::ros_host {

namespace rc = ros_conversions;

MapPublisher::MapPublisher(ros::NodeHandle& private_nh, MapPublisherOptions options,
                           std::function<const Pipeline*()> running_pipeline)
    : nh_(private_nh),
      options_(std::move(options)),
      running_pipeline_(std::move(running_pipeline)) {
  save_ = nh_.advertiseService("save_map", &MapPublisher::onSaveMap, this);
}

PluginBase* MapPublisher::map() const {
  return attached_ && running_pipeline_() == attached_ ? map_ : nullptr;
}

void MapPublisher::attach(Pipeline& pipeline) {
  attached_ = &pipeline;
  map_ = nullptr;
  newest_scan_.reset();
  last_published_t_ = last_scan_t_ = -1e300;
  for (const PluginSpec& spec : pipeline.config().plugins)
    if (spec.class_name == "ins_ndt_fdie::DynamicMap")
      for (const auto& plugin : pipeline.plugins())
        if (plugin->name() == spec.name) map_ = plugin.get();
  if (!map_) return;
  observeBegin(*map_);
  if (!binary_) {  // advertised once: subscribers stay connected across a pipeline restart
    binary_ = nh_.advertise<ins_ndt_fdie_msgs::Octomap>("octomap_binary", 1, /*latch=*/true);
    full_ = nh_.advertise<ins_ndt_fdie_msgs::Octomap>("octomap_full", 1, true);
    cells_ = nh_.advertise<sensor_msgs::PointCloud2>("occupied_cells", 1, true);
    grid_ = nh_.advertise<nav_msgs::OccupancyGrid>("occupancy_grid", 1, true);
    scan_ = nh_.advertise<sensor_msgs::PointCloud2>("registered_scan", 10);
  }
}

void MapPublisher::OnEvent(const mrpt::system::mrptEvent& e) {
  if (auto* scan = e.getAs<RegisteredScanEvent>())
    newest_scan_ = std::make_shared<RegisteredScanEvent>(*scan);  // shares the points
}

template <class Message>
void MapPublisher::publish(ros::Publisher& p, const Message& m) {
  p.publish(m);
  ++counts_[p.getTopic()];
}

void MapPublisher::update(bool force) {
  PluginBase* map = this->map();
  if (!map || !newest_scan_) return;
  const double t = newest_scan_->stamp_s;
  const std::string& frame = newest_scan_->frame_id;
  if (t > last_scan_t_) {
    last_scan_t_ = t;
    publish(scan_, rc::toPointCloud2(*newest_scan_->points_in_map, frame, t));
  }
  if (t <= last_published_t_ || (!force && t < last_published_t_ + options_.publish_period_s))
    return;
  const double body_z_m = newest_scan_->body_in_map.translation().z();
  const double min_z = body_z_m + options_.grid_min_height_m;
  const LocalMapRequest request(min_z, body_z_m + options_.grid_max_height_m);
  map->deliver(request);
  const LocalMapSnapshot& local = *request.reply;
  if (!local.answered) return;
  last_published_t_ = t;
  publish(binary_, rc::toRos(local.binary));
  publish(full_, rc::toRos(local.full));
  publish(cells_, rc::toPointCloud2(local.occupied_cells, frame, local.stamp_s));
  publish(grid_, rc::toOccupancyGrid(local.top_view, frame, local.stamp_s, min_z));
}

bool MapPublisher::onSaveMap(ins_ndt_fdie_msgs::SaveMap::Request& request,
                             ins_ndt_fdie_msgs::SaveMap::Response& response) {
  std::string dir = request.directory;
  if (dir.empty() && !options_.output_dir.empty())
    dir = (std::filesystem::path(options_.output_dir) / "maps").string();
  response.success = false;
  PluginBase* map = this->map();
  if (!map) {
    response.message = "no map: the pipeline has no DynamicMap plugin or has not started";
  } else if (dir.empty()) {
    response.message = "no directory requested and no ~output_dir set";
  } else {
    const SaveMapsRequest request(dir);
    map->deliver(request);
    const SavedMaps& saved = *request.reply;
    response.files = saved.files;
    response.success = saved.answered && saved.error.empty();
    response.message = response.success ? "maps written to " + dir
                       : saved.answered ? saved.error
                                        : "the map plugin did not take the request";
  }
  if (response.success)
    ROS_INFO("save_map: %s", response.message.c_str());
  else
    ROS_WARN("save_map: %s", response.message.c_str());
  return true;
}

}  // namespace ins_ndt_fdie::ros_host
