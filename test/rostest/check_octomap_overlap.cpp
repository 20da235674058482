/**
 * @brief rostest checker node: receives the host's latched octomap_binary, octomap_full and
 * datum, reads each map with the OctoMap library (fromOctomap) and measures how much of it
 * overlaps the simulator's static world (world.bt, in the scenario's ENU frame): the share of
 * the map's occupied cells with an occupied world cell within one world cell. Prints one JSON
 * line and exits 0 when everything arrived (1 on a timeout or an unreadable map).
 *   check_octomap_overlap WORLD.bt SCENARIO.yaml [TIMEOUT_S] [HOST_NAMESPACE]
 */
#include "octomap_conversions.h"

#include "scenario.h"  // src/sim

#include <ins_ndt_fdie/geodesy.h>

#include <octomap/OcTree.h>
#include <ros/ros.h>
#include <sensor_msgs/NavSatFix.h>

#include <cstdio>
#include <memory>
#include <optional>

namespace {

using ins_ndt_fdie::Datum;
using ins_ndt_fdie::Geodetic;

struct Overlap {
  size_t occupied = 0, overlapping = 0;
};

bool occupiedNear(const octomap::OcTree& world, const octomap::point3d& p) {
  const octomap::OcTreeKey k = world.coordToKey(p);
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const octomap::OcTreeKey n(k[0] + dx, k[1] + dy, k[2] + dz);
        const octomap::OcTreeNode* node = world.search(n);
        if (node && world.isNodeOccupied(node)) return true;
      }
  return false;
}

/** Occupied leaves of `map` (frame of `map_datum`) against `world` (frame of `world_datum`). */
Overlap overlap(const octomap::OcTree& map, const Datum& map_datum, const octomap::OcTree& world,
                const Datum& world_datum) {
  Overlap o;
  for (auto it = map.begin_leafs(); it != map.end_leafs(); ++it) {
    if (!map.isNodeOccupied(*it)) continue;
    ++o.occupied;
    const Eigen::Vector3d in_map(it.getX(), it.getY(), it.getZ());
    const Eigen::Vector3d in_world = world_datum.toEnu(map_datum.toGeodetic(in_map));
    if (occupiedNear(world, octomap::point3d(in_world.x(), in_world.y(), in_world.z())))
      ++o.overlapping;
  }
  return o;
}

/** Subscribes to `topic`, keeping its newest message in `latest`. */
template <class M>
ros::Subscriber keepLatest(ros::NodeHandle& nh, const std::string& topic,
                           std::optional<M>& latest) {
  const boost::function<void(const boost::shared_ptr<const M>&)> f =
      [&latest](const boost::shared_ptr<const M>& m) { latest = *m; };
  return nh.subscribe<M>(topic, 1, f);
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "check_octomap_overlap", ros::init_options::AnonymousName);
  if (argc < 3) {
    std::fprintf(stderr, "usage: check_octomap_overlap WORLD.bt SCENARIO.yaml [TIMEOUT_S] [NS]\n");
    return 2;
  }
  const double timeout_s = argc > 3 ? std::atof(argv[3]) : 30.0;
  const std::string ns = argc > 4 ? argv[4] : "/ins_ndt_fdie";
  octomap::OcTree world(0.1);
  if (!world.readBinary(argv[1])) return std::fprintf(stderr, "%s: unreadable\n", argv[1]), 1;
  const auto& h = ins_ndt_fdie::sim::loadScenario(argv[2]).header;
  const Datum world_datum =
      Datum::fromOrigin({h.origin_latitude_deg, h.origin_longitude_deg, h.origin_height_m});

  ros::NodeHandle nh;
  std::optional<ins_ndt_fdie_msgs::Octomap> binary, full;
  std::optional<sensor_msgs::NavSatFix> datum;
  const auto s1 = keepLatest(nh, ns + "/octomap_binary", binary);
  const auto s2 = keepLatest(nh, ns + "/octomap_full", full);
  const auto s3 = keepLatest(nh, ns + "/datum", datum);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && !(binary && full && datum) && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }
  if (!(binary && full && datum))
    return std::fprintf(stderr, "timeout: binary %d full %d datum %d\n", bool(binary), bool(full),
                        bool(datum)),
           1;
  const Datum map_datum = Datum::fromOrigin({datum->latitude, datum->longitude, datum->altitude});
  std::printf("{\"map_frame\": \"%s\"", binary->header.frame_id.c_str());
  for (const auto* m : {&*binary, &*full}) {
    const auto tree = ins_ndt_fdie::ros_conversions::fromOctomap(*m);  // throws if unreadable
    const auto* octree = dynamic_cast<const octomap::OcTree*>(tree.get());
    if (!octree) return std::fprintf(stderr, "not an OcTree: %s\n", m->id.c_str()), 1;
    const Overlap o = overlap(*octree, map_datum, world, world_datum);
    std::printf(", \"%s\": {\"resolution\": %g, \"occupied\": %zu, \"overlapping\": %zu}",
                m->binary ? "binary" : "full", m->resolution, o.occupied, o.overlapping);
  }
  std::printf("}\n");
  return 0;
}
