<!--
  One nodelet of the split deployment (included by localization_split.launch four times).
-->
<launch>
  <arg name="name"/>
  <arg name="type"/>
  <arg name="plugins"/>
  <arg name="pipeline"/>
  <arg name="manager"/>
  <arg name="output_dir"/>
  <arg name="map_frame"/>
  <arg name="base_frame"/>
  <arg name="publish_tf"/>
  <arg name="odom_frame"/>
  <arg name="lidar_frame"/>
  <arg name="imu_topic"/>
  <arg name="gnss_fix_topic"/>
  <arg name="gnss_velocity_topic"/>
  <arg name="wheel_speed_topic"/>
  <arg name="lidar_topic"/>

  <node pkg="nodelet" type="nodelet" name="$(arg name)"
        args="load ins_ndt_fdie/$(arg type) /$(arg manager)" output="screen">
    <param name="pipeline" value="$(arg pipeline)"/>
    <param name="plugins" value="$(arg plugins)"/>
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
