/**
 * @brief The package's messages (msg/) for C++: include them only through this header.
 *
 * gencpp puts a package's messages in the namespace named after the package, ins_ndt_fdie,
 * where the plugins' plain-data types NavState and ScanMatch already live. Here the generated
 * headers (messages and the SaveMap service) are compiled with that namespace spelled
 * ins_ndt_fdie_msgs (the wire names and md5sums, "ins_ndt_fdie/NavState" etc., are string literals
 * and stay as they are), so C++ sees ins_ndt_fdie_msgs::NavState (the message) beside
 * ins_ndt_fdie::NavState (the plugin type). A test checks that no other file includes the generated
 * headers directly.
 */
#pragma once

// The ROS headers first, outside the renaming (they do not mention the package, but they are
// big: keep them out of the macro's reach).
#include <geometry_msgs/Point.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/Vector3.h>
#include <ros/message_operations.h>
#include <ros/serialization.h>
#include <ros/service_traits.h>
#include <ros/types.h>
#include <std_msgs/Header.h>

#define ins_ndt_fdie ins_ndt_fdie_msgs
#include <ins_ndt_fdie/FdieDecision.h>
#include <ins_ndt_fdie/IntegrityStatus.h>
#include <ins_ndt_fdie/NavState.h>
#include <ins_ndt_fdie/Octomap.h>
#include <ins_ndt_fdie/PipelineEvent.h>
#include <ins_ndt_fdie/SaveMap.h>
#include <ins_ndt_fdie/ScanMatch.h>
#undef ins_ndt_fdie
