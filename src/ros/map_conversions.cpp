/** @brief The dynamic map's outputs <-> ROS messages (see map_conversions.h). */
#include "map_conversions.h"

#include "conversions.h"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ins_ndt_fdie::ros_conversions {

ins_ndt_fdie_msgs::Octomap toRos(const OctomapBytes& bytes) {
  ins_ndt_fdie_msgs::Octomap m;
  m.header.frame_id = bytes.frame_id;
  m.header.stamp = toRosTime(bytes.stamp_s);
  m.binary = bytes.binary;
  m.id = bytes.id;
  m.resolution = bytes.resolution;
  m.data = bytes.data;
  return m;
}

OctomapBytes fromRos(const ins_ndt_fdie_msgs::Octomap& m) {
  OctomapBytes bytes;
  bytes.frame_id = m.header.frame_id;
  bytes.stamp_s = m.header.stamp.toSec();
  bytes.binary = m.binary;
  bytes.id = m.id;
  bytes.resolution = m.resolution;
  bytes.data = m.data;
  return bytes;
}

nav_msgs::OccupancyGrid toOccupancyGrid(const TopView& view, const std::string& frame_id,
                                        double stamp_s, double z_m) {
  nav_msgs::OccupancyGrid m;
  m.header.frame_id = frame_id;
  m.header.stamp = toRosTime(stamp_s);
  m.info.map_load_time = m.header.stamp;
  m.info.resolution = static_cast<float>(view.resolution);
  m.info.width = static_cast<uint32_t>(view.width);
  m.info.height = static_cast<uint32_t>(view.height);
  m.info.origin.position.x = view.origin.x();
  m.info.origin.position.y = view.origin.y();
  m.info.origin.position.z = z_m;
  m.info.origin.orientation.w = 1.0;
  m.data = view.occupancy;
  return m;
}

TopView fromOccupancyGrid(const nav_msgs::OccupancyGrid& m) {
  const auto& q = m.info.origin.orientation;
  if (std::abs(std::abs(q.w) - 1.0) > 1e-9)
    throw std::runtime_error("occupancy grid: rotated origin (only axis-aligned grids)");
  if (m.data.size() != size_t(m.info.width) * m.info.height)
    throw std::runtime_error("occupancy grid: " + std::to_string(m.data.size()) +
                             " cells for width x height " + std::to_string(m.info.width) + " x " +
                             std::to_string(m.info.height));
  TopView view;
  view.width = static_cast<int>(m.info.width);
  view.height = static_cast<int>(m.info.height);
  view.resolution = m.info.resolution;
  view.origin = {m.info.origin.position.x, m.info.origin.position.y};
  view.occupancy = m.data;
  view.max_occupied_z.assign(m.data.size(), std::numeric_limits<float>::quiet_NaN());
  return view;
}

sensor_msgs::PointCloud2 toPointCloud2(const std::vector<Eigen::Vector3f>& points,
                                       const std::string& frame_id, double stamp_s) {
  sensor_msgs::PointCloud2 m;
  m.header.frame_id = frame_id;
  m.header.stamp = toRosTime(stamp_s);
  sensor_msgs::PointCloud2Modifier modifier(m);
  modifier.setPointCloud2FieldsByString(1, "xyz");
  modifier.resize(points.size());
  m.height = 1;
  m.width = static_cast<uint32_t>(points.size());
  m.is_dense = true;
  sensor_msgs::PointCloud2Iterator<float> x(m, "x"), y(m, "y"), z(m, "z");
  for (const Eigen::Vector3f& p : points) {
    *x = p.x(), *y = p.y(), *z = p.z();
    ++x, ++y, ++z;
  }
  return m;
}

std::vector<Eigen::Vector3f> fromPointCloud2(const sensor_msgs::PointCloud2& m) {
  for (const char* name : {"x", "y", "z"}) {
    bool found = false;
    for (const auto& f : m.fields)
      if (f.name == name) {
        if (f.datatype != sensor_msgs::PointField::FLOAT32)
          throw std::runtime_error(std::string("point cloud: field ") + name + " is not float32");
        found = true;
      }
    if (!found) throw std::runtime_error(std::string("point cloud: no field ") + name);
  }
  if (m.data.size() < size_t(m.row_step) * m.height || m.row_step < size_t(m.point_step) * m.width)
    throw std::runtime_error("point cloud: data shorter than height x row_step");
  std::vector<Eigen::Vector3f> points;
  points.reserve(size_t(m.width) * m.height);
  sensor_msgs::PointCloud2ConstIterator<float> x(m, "x"), y(m, "y"), z(m, "z");
  for (size_t i = 0; i < size_t(m.width) * m.height; ++i, ++x, ++y, ++z)
    points.emplace_back(*x, *y, *z);
  return points;
}

}  // namespace ins_ndt_fdie::ros_conversions
