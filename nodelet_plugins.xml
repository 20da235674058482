<library path="lib/libins_ndt_fdie_nodelets">
  <class name="ins_ndt_fdie/PipelineNodelet" type="ins_ndt_fdie::ros_host::PipelineNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Hosts the plugins of a pipeline YAML (~pipeline: the offline runner's file) by module and
      class name: subscribes to its input topics, reorders them by stamp as the offline runner
      does, and publishes odometry per solution, tf, the fused fix, the datum, NavState,
      ScanMatch and the plugins' health on /diagnostics.
    </description>
  </class>
  <class name="ins_ndt_fdie/TrajectoryRecorder" type="ins_ndt_fdie::ros_host::TrajectoryRecorderNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Records an odometry topic as received and writes it as a trajectory CSV (the reference
      CSV format of the offline runner) on the ~save service.
    </description>
  </class>
</library>
