<!--
  The split deployment of the localization: one nodelet per plugin kind in one nodelet manager,
  the INS/GNSS filter (filter), NDT matcher (ndt), FDIE arbitrator with the integrity monitor
  (fdie) and dynamic map (map), each hosting its kind's plugins of the pipeline YAML (the
  offline runner's file; *_plugins: their names, "" = every plugin of the kind; a nodelet
  without any is idle) and exchanging their events over intra-process topics
  /ins_ndt_fdie/split/<plugin>, delivered in the offline runner's order. Publishes what
  localization.launch's one host publishes, under the same names (/ins_ndt_fdie/...); each
  nodelet has a ~finish service (/ins_ndt_fdie/<nodelet>/finish).
    roslaunch ins_ndt_fdie localization_split.launch [pipeline:=P.yaml] [lidar_topic:=/points] ...
  play_bag.launch split:=true plays a bag through it.
-->
<launch>
  <arg name="pipeline" default="$(find ins_ndt_fdie)/launch_cfg/pipelines/ins_gnss_lidar_live.yaml"/>
  <arg name="filter_plugins" default=""/>
  <arg name="ndt_plugins" default=""/>
  <arg name="fdie_plugins" default=""/>
  <arg name="map_plugins" default=""/>
  <arg name="imu_topic" default=""/>
  <arg name="gnss_fix_topic" default=""/>
  <arg name="gnss_velocity_topic" default=""/>
  <arg name="wheel_speed_topic" default=""/>
  <arg name="lidar_topic" default=""/>
  <arg name="output_dir" default=""/>
  <arg name="map_frame" default="map"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="publish_tf" default="true"/>
  <arg name="odom_frame" default="odom"/>
  <arg name="lidar_frame" default="velodyne"/>
  <arg name="manager" default="ins_ndt_fdie_manager"/>
  <arg name="start_manager" default="true"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)"
        args="manager" output="screen">
    <param name="num_worker_threads" value="4"/>
  </node>

  <group ns="ins_ndt_fdie">
    <include file="$(find ins_ndt_fdie)/launch_cfg/launch/split_nodelet.launch" pass_all_args="true">
      <arg name="name" value="filter"/>
      <arg name="type" value="InsGnssFilterNodelet"/>
      <arg name="plugins" value="$(arg filter_plugins)"/>
    </include>
    <include file="$(find ins_ndt_fdie)/launch_cfg/launch/split_nodelet.launch" pass_all_args="true">
      <arg name="name" value="ndt"/>
      <arg name="type" value="NdtMatcherNodelet"/>
      <arg name="plugins" value="$(arg ndt_plugins)"/>
    </include>
    <include file="$(find ins_ndt_fdie)/launch_cfg/launch/split_nodelet.launch" pass_all_args="true">
      <arg name="name" value="fdie"/>
      <arg name="type" value="FdieArbitratorNodelet"/>
      <arg name="plugins" value="$(arg fdie_plugins)"/>
    </include>
    <include file="$(find ins_ndt_fdie)/launch_cfg/launch/split_nodelet.launch" pass_all_args="true">
      <arg name="name" value="map"/>
      <arg name="type" value="DynamicMapNodelet"/>
      <arg name="plugins" value="$(arg map_plugins)"/>
    </include>
  </group>
</launch>
