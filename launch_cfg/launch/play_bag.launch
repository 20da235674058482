<!--
  Plays a bag through the localization and leaves its outputs in `out`:
    roslaunch ins_ndt_fdie play_bag.launch bag:=B.bag [pipeline:=P.yaml] [rate:=R] [out:=DIR]
  (split:=true: through the split deployment, localization_split.launch, instead of the one host)
  Exits by itself once the bag has ended and the last scan is processed. DIR/trajectory.csv is
  the primary odometry as a subscriber received it (the reference CSV format of
  `ins_ndt_fdie run`), DIR/maps/ the saved maps (map_origin.yaml: the datum), DIR/topics.txt
  the messages per output topic.
-->
<launch>
  <arg name="bag"/>
  <arg name="pipeline" default="$(find ins_ndt_fdie)/launch_cfg/pipelines/ins_gnss_lidar.yaml"/>
  <arg name="rate" default="1.0"/>
  <arg name="out" default="$(optenv PWD /tmp)/play_bag_output"/>
  <arg name="manager" default="ins_ndt_fdie_manager"/>
  <!-- the split deployment; $INS_NDT_FDIE_SPLIT=true sets it for scripts that run this file -->
  <arg name="split" default="$(optenv INS_NDT_FDIE_SPLIT false)"/>
  <arg name="split_hosts" value="/ins_ndt_fdie/filter,/ins_ndt_fdie/ndt,/ins_ndt_fdie/fdie,/ins_ndt_fdie/map"/>

  <param name="/use_sim_time" value="true"/>

  <include unless="$(arg split)" file="$(find ins_ndt_fdie)/launch_cfg/launch/localization.launch">
    <arg name="pipeline" value="$(arg pipeline)"/>
    <arg name="output_dir" value="$(arg out)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>
  <include if="$(arg split)" file="$(find ins_ndt_fdie)/launch_cfg/launch/localization_split.launch">
    <arg name="pipeline" value="$(arg pipeline)"/>
    <arg name="output_dir" value="$(arg out)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>

  <node pkg="nodelet" type="nodelet" name="trajectory_recorder"
        args="load ins_ndt_fdie/TrajectoryRecorder $(arg manager)" output="screen">
    <remap from="odometry" to="/ins_ndt_fdie/odometry"/>
    <remap from="datum" to="/ins_ndt_fdie/datum"/>
    <param name="output" value="$(arg out)/trajectory.csv"/>
  </node>

  <node pkg="ins_ndt_fdie" type="play_bag_driver" name="play_bag_driver" required="true"
        output="screen" args="--bag $(arg bag) --rate $(arg rate) --out $(arg out)"
        unless="$(arg split)"/>
  <node pkg="ins_ndt_fdie" type="play_bag_driver" name="play_bag_driver" required="true"
        output="screen" if="$(arg split)"
        args="--bag $(arg bag) --rate $(arg rate) --out $(arg out) --hosts $(arg split_hosts)"/>
</launch>
