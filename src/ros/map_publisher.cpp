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

DynamicMap* MapPublisher::map() const {
  return attached_ && running_pipeline_() == attached_ ? map_ : nullptr;
}

void MapPublisher::attach(Pipeline& pipeline) {
  attached_ = &pipeline;
  map_ = nullptr;
  last_published_t_ = last_scan_t_ = -1e300;
  for (const auto& plugin : pipeline.plugins())
    if (auto* map = dynamic_cast<DynamicMap*>(plugin.get())) map_ = map;
  if (!map_) return;
  followed_solution_ = map_->params().solution.empty() ? pipeline.config().primary_solution
                                                       : map_->params().solution;
  for (const auto& plugin : pipeline.plugins()) observeBegin(*plugin);
  if (!binary_) {  // advertised once: subscribers stay connected across a pipeline restart
    binary_ = nh_.advertise<ins_ndt_fdie_msgs::Octomap>("octomap_binary", 1, /*latch=*/true);
    full_ = nh_.advertise<ins_ndt_fdie_msgs::Octomap>("octomap_full", 1, true);
    cells_ = nh_.advertise<sensor_msgs::PointCloud2>("occupied_cells", 1, true);
    grid_ = nh_.advertise<nav_msgs::OccupancyGrid>("occupancy_grid", 1, true);
    scan_ = nh_.advertise<sensor_msgs::PointCloud2>("registered_scan", 10);
  }
}

void MapPublisher::OnEvent(const mrpt::system::mrptEvent& e) {
  if (auto* s = e.getAs<NavSolutionEvent>())
    if (s->solution.solution == followed_solution_ && s->solution.state.position_enu_m.allFinite())
      body_z_m_ = s->solution.state.position_enu_m.z();
}

template <class Message>
void MapPublisher::publish(ros::Publisher& p, const Message& m) {
  p.publish(m);
  ++counts_[p.getTopic()];
}

void MapPublisher::update(bool force) {
  DynamicMap* map = this->map();
  if (!map || map->localMap().scansInserted() == 0) return;
  const double t = map->newestScanTime();
  const std::string& frame = map->params().frame_id;
  if (t > last_scan_t_) {
    last_scan_t_ = t;
    publish(scan_, rc::toPointCloud2(map->newestScanInMap(), frame, t));
  }
  if (t <= last_published_t_ || (!force && t < last_published_t_ + options_.publish_period_s))
    return;
  last_published_t_ = t;
  publish(binary_, rc::toRos(map->localMapBytes(/*binary=*/true)));
  publish(full_, rc::toRos(map->localMapBytes(/*binary=*/false)));
  publish(cells_, rc::toPointCloud2(map->localOccupiedCells(), frame, t));
  const double min_z = body_z_m_ + options_.grid_min_height_m;
  publish(grid_,
          rc::toOccupancyGrid(map->localTopView(min_z, body_z_m_ + options_.grid_max_height_m),
                              frame, t, min_z));
}

bool MapPublisher::onSaveMap(ins_ndt_fdie_msgs::SaveMap::Request& request,
                             ins_ndt_fdie_msgs::SaveMap::Response& response) {
  std::string dir = request.directory;
  if (dir.empty() && !options_.output_dir.empty())
    dir = (std::filesystem::path(options_.output_dir) / "maps").string();
  response.success = false;
  DynamicMap* map = this->map();
  if (!map) {
    response.message = "no map: the pipeline has no DynamicMap plugin or has not started";
  } else if (dir.empty()) {
    response.message = "no directory requested and no ~output_dir set";
  } else {
    try {
      response.files = map->saveMaps(dir);
      response.success = true;
      response.message = "maps written to " + dir;
    } catch (const std::exception& error) {
      response.message = error.what();
    }
  }
  if (response.success)
    ROS_INFO("save_map: %s", response.message.c_str());
  else
    ROS_WARN("save_map: %s", response.message.c_str());
  return true;
}

}  // namespace ins_ndt_fdie::ros_host
