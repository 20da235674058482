/** @brief OctoMap trees <-> ins_ndt_fdie/Octomap (octomap_msgs/Octomap's wire format). */
#include "octomap_conversions.h"

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <sstream>
#include <stdexcept>

namespace ins_ndt_fdie::ros_conversions {
namespace {

/** A tree's data must end exactly where the message does: a short read or trailing bytes mean
 *  a corrupt message. */
bool consumedExactly(std::stringstream& data) {
  return !data.fail() && data.peek() == std::char_traits<char>::eof();
}

void copyStream(const std::stringstream& data, std::vector<int8_t>& out) {
  const std::string bytes = data.str();
  out.assign(bytes.begin(), bytes.end());
}

}  // namespace

ins_ndt_fdie_msgs::Octomap toBinaryOctomap(octomap::OcTree& tree) {
  ins_ndt_fdie_msgs::Octomap m;
  m.binary = true;
  m.id = tree.getTreeType();
  m.resolution = tree.getResolution();
  std::stringstream data;
  if (!tree.writeBinaryData(data)) throw std::runtime_error("octomap: writeBinaryData failed");
  copyStream(data, m.data);
  return m;
}

ins_ndt_fdie_msgs::Octomap toFullOctomap(const octomap::AbstractOcTree& tree) {
  ins_ndt_fdie_msgs::Octomap m;
  m.binary = false;
  m.id = tree.getTreeType();
  m.resolution = tree.getResolution();
  std::stringstream data;
  if (!tree.writeData(data)) throw std::runtime_error("octomap: writeData failed");
  copyStream(data, m.data);
  return m;
}

std::unique_ptr<octomap::AbstractOcTree> fromOctomap(const ins_ndt_fdie_msgs::Octomap& m) {
  if (!(m.resolution > 0.0)) throw std::runtime_error("octomap message: resolution <= 0");
  std::stringstream data(std::string(m.data.begin(), m.data.end()));
  if (m.binary) {
    if (m.id != "OcTree" && m.id != "ColorOcTree")
      throw std::runtime_error("octomap message: binary data of unsupported tree '" + m.id + "'");
    auto tree = std::make_unique<octomap::OcTree>(m.resolution);
    if (!tree->readBinaryData(data) || !consumedExactly(data))
      throw std::runtime_error("octomap message: unreadable binary data");
    return tree;
  }
  std::unique_ptr<octomap::AbstractOcTree> tree(
      octomap::AbstractOcTree::createTree(m.id, m.resolution));
  if (!tree) throw std::runtime_error("octomap message: unknown tree type '" + m.id + "'");
  if (!tree->readData(data) || !consumedExactly(data))
    throw std::runtime_error("octomap message: unreadable data");
  return tree;
}

}  // namespace ins_ndt_fdie::ros_conversions
