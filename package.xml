<?xml version="1.0"?>
<package format="3">
  <name>ins_ndt_fdie</name>
  <version>0.1.0</version>
  <description>
    INS/GNSS/LiDAR vehicle localization and dynamic mapping: a 21-state INS/GNSS EKF, a P2D-NDT
    scan matcher against a sliding-window map and a fault detection, isolation and exclusion
    (FDIE) arbitrator, as MRPT-style plugins wrapped as ROS 1 nodelets, with an OctoMap export.
  </description>
  <maintainer email="dev@ins-ndt-fdie.invalid">ins_ndt_fdie developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>roscpp</depend>
  <depend>std_srvs</depend>
  <depend>topic_tools</depend>
  <depend>rosbag_storage</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_msgs</depend>
  <depend>pcl_conversions</depend>
  <depend>eigen</depend>
  <depend>libpcl-all-dev</depend>
  <depend>mrpt2</depend>
  <depend>octomap</depend>
  <depend>geographiclib</depend>

  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-rosbag</exec_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>mrpt-common</test_depend>

  <exec_depend>rosbag</exec_depend>
  <exec_depend>rospy</exec_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
