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
  <class name="ins_ndt_fdie/InsGnssFilterNodelet" type="ins_ndt_fdie::ros_host::InsGnssFilterNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Split deployment (localization_split.launch): hosts the INS/GNSS filters (InsGnssFilter, GnssOnly) of a
      pipeline YAML (~pipeline; ~plugins: their names, default all of the kind) and exchanges
      their events with the other split nodelets over intra-process topics, in the offline
      runner's order.
    </description>
  </class>
  <class name="ins_ndt_fdie/NdtMatcherNodelet" type="ins_ndt_fdie::ros_host::NdtMatcherNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Split deployment (localization_split.launch): hosts the NDT matchers (NdtMatcher) of a
      pipeline YAML (~pipeline; ~plugins: their names, default all of the kind) and exchanges
      their events with the other split nodelets over intra-process topics, in the offline
      runner's order.
    </description>
  </class>
  <class name="ins_ndt_fdie/FdieArbitratorNodelet" type="ins_ndt_fdie::ros_host::FdieArbitratorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Split deployment (localization_split.launch): hosts the FDIE arbitrators and integrity monitors (FdieArbitrator, IntegrityMonitor) of a
      pipeline YAML (~pipeline; ~plugins: their names, default all of the kind) and exchanges
      their events with the other split nodelets over intra-process topics, in the offline
      runner's order.
    </description>
  </class>
  <class name="ins_ndt_fdie/DynamicMapNodelet" type="ins_ndt_fdie::ros_host::DynamicMapNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Split deployment (localization_split.launch): hosts the dynamic maps (DynamicMap): and publishes the maps of a
      pipeline YAML (~pipeline; ~plugins: their names, default all of the kind) and exchanges
      their events with the other split nodelets over intra-process topics, in the offline
      runner's order.
    </description>
  </class>
</library>
