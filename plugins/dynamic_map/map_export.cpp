/** @brief OccupancyGrid export: OcTree, OctoMap bytes, top view, .bt/.ot/.pcd/.png files. */
#include "map_export.h"

#include "png_writer.h"

#include <ins_ndt_fdie/pcd_file.h>

#include <octomap/AbstractOcTree.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace ins_ndt_fdie {

std::unique_ptr<octomap::OcTree> toOcTree(const OccupancyGrid& grid, double t) {
  auto tree = std::make_unique<octomap::OcTree>(grid.resolution());
  const OccupancyModel& m = grid.model();
  tree->setProbHit(octomap::probability(m.hit_log_odds));
  tree->setProbMiss(octomap::probability(m.miss_log_odds));
  tree->setClampingThresMin(octomap::probability(m.clamp_min_log_odds));
  tree->setClampingThresMax(octomap::probability(m.clamp_max_log_odds));
  grid.forEachKnown(t, [&](const octomap::OcTreeKey& k, float log_odds) {
    tree->setNodeValue(k, log_odds, true);
  });
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

OctomapBytes octomapBytes(const octomap::OcTree& tree, bool binary) {
  std::stringstream stream;
  const bool ok = binary ? bool(tree.writeBinaryData(stream)) : bool(tree.writeData(stream));
  if (!ok) throw std::runtime_error("cannot serialize the OctoMap");
  const std::string data = stream.str();
  OctomapBytes bytes;
  bytes.id = tree.getTreeType();
  bytes.resolution = tree.getResolution();
  bytes.binary = binary;
  bytes.data.assign(data.begin(), data.end());
  return bytes;
}

std::unique_ptr<octomap::OcTree> treeFromBytes(const OctomapBytes& bytes) {
  if (bytes.id != "OcTree" || !(bytes.resolution > 0.0))
    throw std::runtime_error("OctoMap bytes: expected id OcTree and a positive resolution, got '" +
                             bytes.id + "'");
  auto tree = std::make_unique<octomap::OcTree>(bytes.resolution);
  std::stringstream stream(std::string(bytes.data.begin(), bytes.data.end()));
  const bool ok = bytes.binary ? bool(tree->readBinaryData(stream)) : bool(tree->readData(stream));
  if (!ok) throw std::runtime_error("OctoMap bytes: malformed data");
  return tree;
}

TopView topView(const OccupancyGrid& grid, double t, double min_z_m, double max_z_m) {
  TopView view;
  view.resolution = grid.resolution();
  int min_x = INT32_MAX, min_y = INT32_MAX, max_x = INT32_MIN, max_y = INT32_MIN;
  const auto in_band = [&](const octomap::OcTreeKey& k) {
    const double z = grid.center(k).z();
    return z >= min_z_m && z <= max_z_m;
  };
  grid.forEachKnown(t, [&](const octomap::OcTreeKey& k, float) {
    if (!in_band(k)) return;
    min_x = std::min<int>(min_x, k[0]), max_x = std::max<int>(max_x, k[0]);
    min_y = std::min<int>(min_y, k[1]), max_y = std::max<int>(max_y, k[1]);
  });
  if (min_x > max_x) return view;
  view.width = max_x - min_x + 1;
  view.height = max_y - min_y + 1;
  const Eigen::Vector3d corner = grid.center(octomap::OcTreeKey(min_x, min_y, 0));
  view.origin = corner.head<2>() - Eigen::Vector2d::Constant(0.5 * view.resolution);
  const size_t cells = size_t(view.width) * view.height;
  view.occupancy.assign(cells, -1);
  view.max_occupied_z.assign(cells, std::numeric_limits<float>::quiet_NaN());
  grid.forEachKnown(t, [&](const octomap::OcTreeKey& k, float log_odds) {
    if (!in_band(k)) return;
    const size_t i = size_t(k[1] - min_y) * view.width + (k[0] - min_x);
    if (log_odds > 0.f) {
      view.occupancy[i] = 100;
      const float z = static_cast<float>(grid.center(k).z());
      if (!(view.max_occupied_z[i] >= z)) view.max_occupied_z[i] = z;
    } else if (view.occupancy[i] < 0) {
      view.occupancy[i] = 0;
    }
  });
  return view;
}

void writeTopViewPng(const TopView& view, const std::string& path) {
  if (view.width == 0) throw std::runtime_error(path + ": the map is empty, no top view");
  float low = INFINITY, high = -INFINITY;
  for (float z : view.max_occupied_z)
    if (std::isfinite(z)) low = std::min(low, z), high = std::max(high, z);
  std::vector<uint8_t> rgb(size_t(view.width) * view.height * 3, 255);
  for (int row = 0; row < view.height; ++row) {
    const int y = view.height - 1 - row;  // north up
    for (int x = 0; x < view.width; ++x) {
      const size_t i = size_t(y) * view.width + x;
      uint8_t* px = &rgb[(size_t(row) * view.width + x) * 3];
      if (view.occupancy[i] == 0) {
        px[0] = px[1] = px[2] = 225;
      } else if (view.occupancy[i] == 100) {
        const float f = high > low ? (view.max_occupied_z[i] - low) / (high - low) : 0.5f;
        px[0] = static_cast<uint8_t>(40 + 215 * f);
        px[1] = static_cast<uint8_t>(40 + 60 * (1.f - std::abs(2.f * f - 1.f)));
        px[2] = static_cast<uint8_t>(40 + 215 * (1.f - f));
      }
    }
  }
  writeRgbPng(path, view.width, view.height, rgb);
}

std::vector<Eigen::Vector3f> occupiedCenters(const OccupancyGrid& grid, double t) {
  std::vector<Eigen::Vector3f> centers;
  grid.forEachKnown(t, [&](const octomap::OcTreeKey& k, float log_odds) {
    if (log_odds > 0.f) centers.push_back(grid.center(k).cast<float>());
  });
  return centers;
}

std::vector<std::string> writeMapFiles(const OccupancyGrid& grid, double t, const std::string& dir,
                                       const std::string& stem) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw std::runtime_error(dir + ": cannot create the map folder: " + error.message());
  const std::string base = (std::filesystem::path(dir) / stem).string();
  const std::unique_ptr<octomap::OcTree> tree = toOcTree(grid, t);
  // .ot first: OcTree::writeBinary turns the tree itself to maximum likelihood
  if (!tree->write(base + ".ot")) throw std::runtime_error(base + ".ot: cannot write");
  if (!tree->writeBinary(base + ".bt")) throw std::runtime_error(base + ".bt: cannot write");
  std::vector<LidarPoint> points;
  for (const Eigen::Vector3f& c : occupiedCenters(grid, t)) {
    LidarPoint p;
    p.x = c.x(), p.y = c.y(), p.z = c.z();
    points.push_back(p);
  }
  writePcdFile(base + ".pcd", points);
  const TopView view = topView(grid, t, -INFINITY, INFINITY);
  if (view.width > 0) writeTopViewPng(view, base + "_top.png");
  return {base + ".bt", base + ".ot", base + ".pcd", base + "_top.png"};
}

}  // namespace ins_ndt_fdie
