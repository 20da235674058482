/**
 * @brief Records a solution's odometry as a subscriber receives it and writes it in the
 * reference CSV format (what `ins_ndt_fdie run` writes as trajectory.csv), with the datum of
 * the latched datum topic. Subscribes `odometry` (nav_msgs/Odometry) and `datum`
 * (sensor_msgs/NavSatFix); params ~output (CSV path), ~solution (name in the file header),
 * ~expected (messages the publisher sent, set before calling save; -1: do not check).
 * Service ~save (std_srvs/Trigger): fails with "received N of M" until all expected messages
 * have arrived, then writes the file.
 */
#include "conversions.h"

#include <ins_ndt_fdie/pipeline.h>
#include <ins_ndt_fdie/trajectory.h>

#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <pluginlib/class_list_macros.hpp>
#include <std_srvs/Trigger.h>

#include <filesystem>
#include <optional>

namespace ins_ndt_fdie::ros_host {

class TrajectoryRecorderNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    solution_ = pnh.param<std::string>("solution", "odometry");
    output_ = pnh.param<std::string>("output", "trajectory.csv");
    const boost::function<void(const nav_msgs::Odometry::ConstPtr&)> on_odometry =
        [this](const nav_msgs::Odometry::ConstPtr& m) {
          epochs_.push_back(ros_conversions::fromOdometry(*m, solution_));
        };
    const boost::function<void(const sensor_msgs::NavSatFix::ConstPtr&)> on_datum =
        [this](const sensor_msgs::NavSatFix::ConstPtr& m) {
          origin_ = Geodetic{m->latitude, m->longitude, m->altitude};
        };
    odometry_ = nh.subscribe<nav_msgs::Odometry>("odometry", 100000, on_odometry);
    datum_ = nh.subscribe<sensor_msgs::NavSatFix>("datum", 1, on_datum);
    save_ = pnh.advertiseService("save", &TrajectoryRecorderNodelet::onSave, this);
  }

  bool onSave(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
    const int expected = getPrivateNodeHandle().param("expected", -1);
    response.success = false;
    if (expected >= 0 && epochs_.size() < static_cast<size_t>(expected)) {
      response.message = "received " + std::to_string(epochs_.size()) + " of " +
                         std::to_string(expected) + " odometry messages";
      return true;
    }
    if (!origin_) {
      response.message = "no datum received on " + datum_.getTopic();
      return true;
    }
    const Trajectory t = trajectoryOf(epochs_, Datum::fromOrigin(*origin_));
    const std::filesystem::path dir = std::filesystem::path(output_).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
    writeTrajectoryCsv(output_, t,
                       "solution: " + solution_ + " (as received on " + odometry_.getTopic() + ")");
    response.success = true;
    response.message = std::to_string(t.size()) + " epochs written to " + output_;
    return true;
  }

  std::string solution_, output_;
  std::vector<NavSolution> epochs_;
  std::optional<Geodetic> origin_;
  ros::Subscriber odometry_, datum_;
  ros::ServiceServer save_;
};

}  // namespace ins_ndt_fdie::ros_host

PLUGINLIB_EXPORT_CLASS(ins_ndt_fdie::ros_host::TrajectoryRecorderNodelet, nodelet::Nodelet)
