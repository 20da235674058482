<!--
  The localization: a nodelet manager with the pipeline host nodelet, which builds the plugins
  of a pipeline YAML (the offline runner's file) and publishes, under /ins_ndt_fdie:
  odometry/<solution> (and odometry: the primary), fix, datum (latched), nav_state/<source>,
  scan_match/<source>, tf map -> odom -> base_link (or map -> base_link with odom_frame:=''),
  /diagnostics and, for a pipeline with a DynamicMap, octomap_binary, octomap_full,
  occupied_cells, occupancy_grid (latched) and the ~save_map service.
    roslaunch ins_ndt_fdie localization.launch [pipeline:=P.yaml] [lidar_topic:=/points] ...
  An empty *_topic argument keeps the pipeline's topic.
-->
<launch>
  <arg name="pipeline" default="$(find ins_ndt_fdie)/launch_cfg/pipelines/ins_gnss_lidar_live.yaml"/>
  <arg name="imu_topic" default=""/>
  <arg name="gnss_fix_topic" default=""/>
  <arg name="gnss_velocity_topic" default=""/>
  <arg name="wheel_speed_topic" default=""/>
  <arg name="lidar_topic" default=""/>
  <arg name="output_dir" default=""/>
  <arg name="map_frame" default="map"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="publish_tf" default="true"/>
  <!-- REP-105 tf map -> odom (identity, /tf_static) -> base_link; "" for map -> base_link -->
  <arg name="odom_frame" default="odom"/>
  <!-- frame_id the LiDAR clouds must have (the params' lidar_frame: the extrinsics are for it;
       other clouds are counted skips, a missing tf base_frame <- lidar_frame is reported) -->
  <arg name="lidar_frame" default="velodyne"/>
  <arg name="manager" default="ins_ndt_fdie_manager"/>
  <arg name="start_manager" default="true"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)"
        args="manager" output="screen">
    <param name="num_worker_threads" value="4"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="ins_ndt_fdie"
        args="load ins_ndt_fdie/PipelineNodelet $(arg manager)" output="screen">
    <param name="pipeline" value="$(arg pipeline)"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <param name="frames/lidar" value="$(arg lidar_frame)"/>
    <param name="topics/imu" value="$(arg imu_topic)"/>
    <param name="topics/gnss_fix" value="$(arg gnss_fix_topic)"/>
    <param name="topics/gnss_velocity" value="$(arg gnss_velocity_topic)"/>
    <param name="topics/wheel_speed" value="$(arg wheel_speed_topic)"/>
    <param name="topics/lidar" value="$(arg lidar_topic)"/>
  </node>
</launch>
