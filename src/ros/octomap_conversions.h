/**
 * @brief OctoMap trees <-> ins_ndt_fdie/Octomap (octomap_msgs/Octomap's wire format), as
 * octomap_msgs' conversions.h does it: binary = writeBinaryData (free/occupied only), full =
 * writeData (occupancy log-odds).
 */
#pragma once

#include "messages.h"

#include <memory>

namespace octomap {
class AbstractOcTree;
class OcTree;
}  // namespace octomap

namespace ins_ndt_fdie::ros_conversions {

/** Binary (.bt content) message of an occupancy tree; header left to the caller. */
ins_ndt_fdie_msgs::Octomap toBinaryOctomap(octomap::OcTree& tree);
/** Full (.ot content) message of any tree. */
ins_ndt_fdie_msgs::Octomap toFullOctomap(const octomap::AbstractOcTree& tree);
/** The tree of a binary or full message; throws std::runtime_error if it cannot be read. */
std::unique_ptr<octomap::AbstractOcTree> fromOctomap(const ins_ndt_fdie_msgs::Octomap& m);

}  // namespace ins_ndt_fdie::ros_conversions
