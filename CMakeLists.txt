cmake_minimum_required(VERSION 3.16)
project(ins_ndt_fdie)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Sanitizer and fuzzing builds (scripts/fuzz; the normal build has neither).
option(INS_NDT_FDIE_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(INS_NDT_FDIE_FUZZ "Build the libFuzzer harnesses fuzz_* (clang; implies the sanitizers)" OFF)
if(INS_NDT_FDIE_SANITIZE OR INS_NDT_FDIE_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(INS_NDT_FDIE_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# -O3 for the compute-heavy libraries (simulator, INS, NDT, map) in the normal build; the
# sanitizer and fuzz builds keep their build type's -O1: instrumented -O3 builds of these
# Eigen-heavy sources take several times longer to compile.
set(ins_ndt_fdie_fast_code_flags -O3)
if(INS_NDT_FDIE_SANITIZE OR INS_NDT_FDIE_FUZZ)
  set(ins_ndt_fdie_fast_code_flags)
endif()

# ---------------------------------------------------------------------------------------------
# Dependencies
# ---------------------------------------------------------------------------------------------
find_package(catkin REQUIRED COMPONENTS
  roscpp rosbag_storage std_msgs sensor_msgs geometry_msgs nav_msgs diagnostic_msgs
  nodelet pluginlib tf2 tf2_ros tf2_eigen pcl_conversions tf2_msgs std_srvs topic_tools
  message_generation roscpp_serialization)
find_package(Eigen3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common io registration filters search kdtree)
foreach(mrpt_module core rtti system containers io serialization obs poses math)
  find_package(mrpt-${mrpt_module} REQUIRED)
endforeach()
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(octomap REQUIRED)

# Messages (msg/): the plugins' outputs; Octomap.msg has octomap_msgs/Octomap's exact fields.
add_message_files(FILES NavState.msg ScanMatch.msg IntegrityStatus.msg
  FdieDecision.msg Octomap.msg PipelineEvent.msg)
add_service_files(FILES SaveMap.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ins_ndt_fdie_core ins_ndt_fdie_io
  CATKIN_DEPENDS rosbag_storage sensor_msgs geometry_msgs std_msgs message_runtime)

# ---------------------------------------------------------------------------------------------
# House rule (DESIGN.md section 2): ROS-free code never includes ROS headers.
# ---------------------------------------------------------------------------------------------
file(GLOB_RECURSE ros_free_sources
  ${PROJECT_SOURCE_DIR}/src/core/* ${PROJECT_SOURCE_DIR}/src/io/* ${PROJECT_SOURCE_DIR}/src/sim/*
  ${PROJECT_SOURCE_DIR}/plugins/* ${PROJECT_SOURCE_DIR}/include/*)
foreach(source_file ${ros_free_sources})
  file(STRINGS ${source_file} ros_includes REGEX "#include *[<\"](ros/|nodelet/|pluginlib/|tf2_ros/)")
  if(ros_includes)
    message(FATAL_ERROR "ROS header in ROS-free code ${source_file}: ${ros_includes}")
  endif()
endforeach()

set(PLUGIN_DIR_AT_BUILD ${CATKIN_DEVEL_PREFIX}/lib)
set(PLUGIN_DIR_INSTALLED ${CMAKE_INSTALL_PREFIX}/lib)

# ---------------------------------------------------------------------------------------------
# ROS-free core: types, geodesy, config, plugin kernel, pipeline, trajectories, evaluation
# ---------------------------------------------------------------------------------------------
add_library(ins_ndt_fdie_core SHARED
  src/core/attitude.cpp
  src/core/config.cpp
  src/core/evaluation.cpp
  src/core/evaluation_report.cpp
  src/core/evaluation_common_epochs.cpp
  src/core/geodesy.cpp
  src/core/imu_grades.cpp
  src/core/input_health.cpp
  src/core/live_pipeline.cpp
  src/core/odometry_drift.cpp
  src/core/pipeline.cpp
  src/core/pipeline_part.cpp
  src/core/pipeline_config.cpp
  src/core/pose_timeline.cpp
  src/core/plugin_base.cpp
  src/core/plugin_loader.cpp
  src/core/sensor_source.cpp
  src/core/solution_files.cpp
  src/core/time_ordering_buffer.cpp
  src/core/trajectory.cpp
  src/core/types.cpp)
target_include_directories(ins_ndt_fdie_core PUBLIC include ${EIGEN3_INCLUDE_DIR}
  ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(ins_ndt_fdie_core PUBLIC mrpt::core mrpt::rtti mrpt::system
  mrpt::containers ${GeographicLib_LIBRARIES} PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(ins_ndt_fdie_core PRIVATE
  INS_NDT_FDIE_PLUGIN_DIR_AT_BUILD="${PLUGIN_DIR_AT_BUILD}"
  INS_NDT_FDIE_PLUGIN_DIR_INSTALLED="${PLUGIN_DIR_INSTALLED}")

# ---------------------------------------------------------------------------------------------
# Data sources: rosbag (storage API only, no master) and MRPT rawlog
# ---------------------------------------------------------------------------------------------
add_library(ins_ndt_fdie_io SHARED
  src/io/bag_chunk_decompression.cpp
  src/io/bag_chunk_scanner.cpp
  src/io/bag_fault_injection.cpp
  src/io/bag_file_check.cpp
  src/io/bag_fault_spec.cpp
  src/io/bag_message_decoding.cpp
  src/io/bag_source.cpp
  src/io/bag_writer.cpp
  src/io/pcd_file.cpp
  src/io/pointcloud2_decoding.cpp
  src/io/rawlog_conversions.cpp
  src/io/rawlog_lookahead_stream.cpp
  src/io/rawlog_object_check.cpp
  src/io/rawlog_source.cpp
  src/io/ros_message_bounds.cpp
  src/io/sensor_msg_decoding.cpp
  src/io/velodyne_decoding.cpp)
# src/io: the decoders and the bag writer, for the command-line programs, benches and tests.
target_include_directories(ins_ndt_fdie_io PUBLIC include src/io PRIVATE ${catkin_INCLUDE_DIRS})
# Of ROS only the bag storage API (with its lz4 and serialization); no roscpp, no master.
target_link_libraries(ins_ndt_fdie_io PUBLIC ins_ndt_fdie_core
  PRIVATE mrpt::obs mrpt::io mrpt::serialization mrpt::poses ${rosbag_storage_LIBRARIES}
  ${roscpp_serialization_LIBRARIES} bz2)

# ---------------------------------------------------------------------------------------------
# Scenario simulator: procedural world, route, VLP-16 ray casting (ROS-free)
# ---------------------------------------------------------------------------------------------
add_library(ins_ndt_fdie_sim SHARED
  src/sim/gnss_error_series.cpp
  src/sim/gnss_faults.cpp
  src/sim/gnss_generator.cpp
  src/sim/gnss_sky_model.cpp
  src/sim/ground.cpp
  src/sim/imu_generator.cpp
  src/sim/kinematic_trajectory.cpp
  src/sim/primitives.cpp
  src/sim/ray_caster.cpp
  src/sim/ray_ground.cpp
  src/sim/reference_trajectory.cpp
  src/sim/route.cpp
  src/sim/route_path.cpp
  src/sim/route_trajectory.cpp
  src/sim/scenario.cpp
  src/sim/sim_source.cpp
  src/sim/simulation.cpp
  src/sim/speed_profile.cpp
  src/sim/street_furniture.cpp
  src/sim/vlp16.cpp
  src/sim/world.cpp
  src/sim/world_builder.cpp)
target_include_directories(ins_ndt_fdie_sim PUBLIC src/sim)
target_link_libraries(ins_ndt_fdie_sim PUBLIC ins_ndt_fdie_core)
target_compile_options(ins_ndt_fdie_sim PRIVATE ${ins_ndt_fdie_fast_code_flags})

# ---------------------------------------------------------------------------------------------
# Plugin modules (loaded at run time with mrpt::system::loadPluginModule)
# ---------------------------------------------------------------------------------------------
function(ins_ndt_fdie_plugin name)
  add_library(ins_ndt_fdie_${name} SHARED ${ARGN})
  target_link_libraries(ins_ndt_fdie_${name} PRIVATE ins_ndt_fdie_core)
  set_target_properties(ins_ndt_fdie_${name} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/lib)
  install(TARGETS ins_ndt_fdie_${name} LIBRARY DESTINATION lib)
endfunction()

ins_ndt_fdie_plugin(gnss_only
  plugins/gnss_only/gnss_only.cpp
  plugins/gnss_only/register.cpp)

# INS/GNSS filter algorithms (strapdown, 21-state error-state EKF, updates, RTS smoother).
add_library(ins_ndt_fdie_ins SHARED
  plugins/ins_gnss_filter/chi2.cpp
  plugins/ins_gnss_filter/error_dynamics.cpp
  plugins/ins_gnss_filter/error_state_ekf.cpp
  plugins/ins_gnss_filter/frame_boundary.cpp
  plugins/ins_gnss_filter/gnss_lockout_tracker.cpp
  plugins/ins_gnss_filter/imu_flat_top_detector.cpp
  plugins/ins_gnss_filter/initial_alignment.cpp
  plugins/ins_gnss_filter/ins_gnss_core.cpp
  plugins/ins_gnss_filter/ins_gnss_core_alignment.cpp
  plugins/ins_gnss_filter/ins_gnss_core_latency.cpp
  plugins/ins_gnss_filter/ins_gnss_core_noise_bootstrap.cpp
  plugins/ins_gnss_filter/ins_gnss_core_updates.cpp
  plugins/ins_gnss_filter/ins_state.cpp
  plugins/ins_gnss_filter/measurement_latency.cpp
  plugins/ins_gnss_filter/measurement_models.cpp
  plugins/ins_gnss_filter/noise_scale_estimator.cpp
  plugins/ins_gnss_filter/pose_clones.cpp
  plugins/ins_gnss_filter/relative_pose_model.cpp
  plugins/ins_gnss_filter/rts_smoother.cpp
  plugins/ins_gnss_filter/stationarity_detector.cpp
  plugins/ins_gnss_filter/strapdown.cpp)
target_include_directories(ins_ndt_fdie_ins PUBLIC plugins/ins_gnss_filter)
target_link_libraries(ins_ndt_fdie_ins PUBLIC ins_ndt_fdie_core)
target_compile_options(ins_ndt_fdie_ins PRIVATE ${ins_ndt_fdie_fast_code_flags})

ins_ndt_fdie_plugin(ins_gnss_filter
  plugins/ins_gnss_filter/ins_gnss_filter.cpp
  plugins/ins_gnss_filter/register.cpp)
target_link_libraries(ins_ndt_fdie_ins_gnss_filter PRIVATE ins_ndt_fdie_ins)

# NDT registration algorithms (P2D-NDT, sliding window, IDM, selection rule, preprocessing):
# a library of their own so that tests and benchmarks link them without the plugin.
add_library(ins_ndt_fdie_ndt SHARED
  plugins/ndt_matcher/more_thuente.cpp
  plugins/ndt_matcher/chunk_pool.cpp
  plugins/ndt_matcher/geometric_degeneracy.cpp
  plugins/ndt_matcher/ndt_covariance_model.cpp
  plugins/ndt_matcher/ndt_voxel_map.cpp
  plugins/ndt_matcher/overlapping_grids.cpp
  plugins/ndt_matcher/p2d_ndt.cpp
  plugins/ndt_matcher/p2d_ndt_derivatives.cpp
  plugins/ndt_matcher/scan_analysis.cpp
  plugins/ndt_matcher/scan_preprocessing.cpp
  plugins/ndt_matcher/sliding_window_ndt.cpp
  plugins/ndt_matcher/voxel_filter.cpp)
target_include_directories(ins_ndt_fdie_ndt PUBLIC plugins/ndt_matcher)
target_link_libraries(ins_ndt_fdie_ndt PUBLIC ins_ndt_fdie_core Threads::Threads)
target_compile_options(ins_ndt_fdie_ndt PRIVATE ${ins_ndt_fdie_fast_code_flags})

ins_ndt_fdie_plugin(ndt_matcher
  plugins/ndt_matcher/ndt_matcher.cpp
  plugins/ndt_matcher/ndt_matcher_scan.cpp
  plugins/ndt_matcher/ndt_scan_csv.cpp
  plugins/ndt_matcher/register.cpp)
# The mapping FDI (plugins/fdie_arbitrator/mapping_fdi) runs inside the matcher, before a scan
# enters the window.
target_link_libraries(ins_ndt_fdie_ndt_matcher PRIVATE ins_ndt_fdie_ndt ins_ndt_fdie_fdie)

# FDIE arbitrator algorithms (paper section 2.4: FDI for mapping, FDE for odometry, integrity).
add_library(ins_ndt_fdie_fdie SHARED
  plugins/fdie_arbitrator/fdie_checks.cpp
  plugins/fdie_arbitrator/fdie_decision_log.cpp
  plugins/fdie_arbitrator/mapping_fdi.cpp
  plugins/fdie_arbitrator/odometry_fde.cpp)
target_include_directories(ins_ndt_fdie_fdie PUBLIC plugins/fdie_arbitrator)
target_link_libraries(ins_ndt_fdie_fdie PUBLIC ins_ndt_fdie_core PRIVATE ins_ndt_fdie_ins)

ins_ndt_fdie_plugin(fdie_arbitrator
  plugins/fdie_arbitrator/fdie_arbitrator.cpp
  plugins/fdie_arbitrator/register.cpp)
target_link_libraries(ins_ndt_fdie_fdie_arbitrator PRIVATE ins_ndt_fdie_fdie)

# Integrity (protection levels by solution separation, alert limits) in a library of their own
# (tests, bench) and the plugin that runs them per epoch of the primary solution.
add_library(ins_ndt_fdie_integrity SHARED
  plugins/integrity_monitor/alert_limits.cpp
  plugins/integrity_monitor/consistency_inflation.cpp
  plugins/integrity_monitor/integrity_csv.cpp
  plugins/integrity_monitor/integrity_evaluator.cpp
  plugins/integrity_monitor/protection_levels.cpp)
target_include_directories(ins_ndt_fdie_integrity PUBLIC plugins/integrity_monitor)
target_link_libraries(ins_ndt_fdie_integrity PUBLIC ins_ndt_fdie_core)

ins_ndt_fdie_plugin(integrity_monitor
  plugins/integrity_monitor/integrity_monitor.cpp
  plugins/integrity_monitor/register.cpp)
target_link_libraries(ins_ndt_fdie_integrity_monitor PRIVATE ins_ndt_fdie_integrity)

# Dynamic map (local sliding-window OctoMap and drive map): the grid, ray casting and export in a
# library of their own (tests, bench); the plugin reuses the NDT matcher's deskew and cropping.
add_library(ins_ndt_fdie_map SHARED
  plugins/dynamic_map/dynamic_map.cpp
  plugins/dynamic_map/dynamic_map_outputs.cpp
  plugins/dynamic_map/dynamic_map_params.cpp
  plugins/dynamic_map/map_export.cpp
  plugins/dynamic_map/map_quality.cpp
  plugins/dynamic_map/occupancy_grid.cpp
  plugins/dynamic_map/png_writer.cpp
  plugins/dynamic_map/solution_track.cpp)
target_include_directories(ins_ndt_fdie_map PUBLIC plugins/dynamic_map ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(ins_ndt_fdie_map PUBLIC ins_ndt_fdie_core ${OCTOMAP_LIBRARIES}
  PRIVATE ins_ndt_fdie_io ins_ndt_fdie_ndt z)
target_compile_options(ins_ndt_fdie_map PRIVATE ${ins_ndt_fdie_fast_code_flags})

ins_ndt_fdie_plugin(dynamic_map plugins/dynamic_map/register.cpp)
target_link_libraries(ins_ndt_fdie_dynamic_map PRIVATE ins_ndt_fdie_map)

# ---------------------------------------------------------------------------------------------
# ROS 1 face (src/ros, the only code that includes roscpp): message conversions and nodelets
# ---------------------------------------------------------------------------------------------
add_library(ins_ndt_fdie_ros_conversions SHARED
  src/ros/conversions.cpp
  src/ros/conversions_fdie.cpp
  src/ros/conversions_scan_match.cpp
  src/ros/map_conversions.cpp
  src/ros/octomap_conversions.cpp
  src/ros/part_message_conversions.cpp)
target_include_directories(ins_ndt_fdie_ros_conversions PUBLIC ${catkin_INCLUDE_DIRS}
  ${CATKIN_DEVEL_PREFIX}/include ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(ins_ndt_fdie_ros_conversions PUBLIC ins_ndt_fdie_core
  ${catkin_LIBRARIES} ${OCTOMAP_LIBRARIES})
add_dependencies(ins_ndt_fdie_ros_conversions ${PROJECT_NAME}_generate_messages_cpp)

# The nodelets (nodelet_plugins.xml): the pipeline host, the trajectory recorder and the split
# deployment's nodelets, one per plugin kind. They see the plugins through their events only
# (a DynamicMap's maps: include/ins_ndt_fdie/map_events.h), so they link no plugin code.
add_library(ins_ndt_fdie_nodelets SHARED
  src/ros/event_publisher.cpp
  src/ros/host_params.cpp
  src/ros/input_subscribers.cpp
  src/ros/map_publisher.cpp
  src/ros/pipeline_nodelet.cpp
  src/ros/trajectory_recorder_nodelet.cpp
  src/ros/hosted_plugins.cpp
  src/ros/part_nodelet.cpp
  src/ros/ins_gnss_filter_nodelet.cpp
  src/ros/ndt_matcher_nodelet.cpp
  src/ros/fdie_arbitrator_nodelet.cpp
  src/ros/dynamic_map_nodelet.cpp)
target_link_libraries(ins_ndt_fdie_nodelets PRIVATE ins_ndt_fdie_ros_conversions ins_ndt_fdie_io
  ${catkin_LIBRARIES})
# The host loads the plugin modules at run time; build them with it.
add_dependencies(ins_ndt_fdie_nodelets ins_ndt_fdie_gnss_only ins_ndt_fdie_ins_gnss_filter
  ins_ndt_fdie_ndt_matcher ins_ndt_fdie_fdie_arbitrator ins_ndt_fdie_dynamic_map)
install(TARGETS ins_ndt_fdie_ros_conversions ins_ndt_fdie_nodelets
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/play_bag_driver scripts/plot_report.py scripts/plot_world.py
  bench/ros_realtime.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---------------------------------------------------------------------------------------------
# Command-line program: ins_ndt_fdie run | eval
# ---------------------------------------------------------------------------------------------
add_executable(ins_ndt_fdie
  src/apps/main.cpp
  src/apps/command_line.cpp
  src/apps/eval_command.cpp
  src/apps/params_command.cpp
  src/apps/bench_command.cpp
  src/apps/run_command.cpp
  src/apps/sim_command.cpp
  src/apps/inject_command.cpp)
target_link_libraries(ins_ndt_fdie PRIVATE ins_ndt_fdie_core ins_ndt_fdie_io ins_ndt_fdie_sim
  ${OCTOMAP_LIBRARIES})
target_include_directories(ins_ndt_fdie PRIVATE ${OCTOMAP_INCLUDE_DIRS})
set_target_properties(ins_ndt_fdie PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS ins_ndt_fdie_core ins_ndt_fdie_io ins_ndt_fdie_ndt ins_ndt_fdie_sim ins_ndt_fdie_ins
  ins_ndt_fdie_fdie ins_ndt_fdie_integrity ins_ndt_fdie_map
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS ins_ndt_fdie RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---------------------------------------------------------------------------------------------
# Benchmarks: programs beside ins_ndt_fdie, run as `ins_ndt_fdie bench NAME` (not by the tests)
# ---------------------------------------------------------------------------------------------
function(ins_ndt_fdie_bench name)
  add_executable(ins_ndt_fdie_bench_${name} ${ARGN})
  set_target_properties(ins_ndt_fdie_bench_${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  # Installed beside ins_ndt_fdie, where `ins_ndt_fdie bench NAME` looks for them.
  install(TARGETS ins_ndt_fdie_bench_${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()
ins_ndt_fdie_bench(ins_throughput bench/ins_gnss_filter_throughput.cpp)
target_link_libraries(ins_ndt_fdie_bench_ins_throughput PRIVATE ins_ndt_fdie_ins ins_ndt_fdie_sim)
ins_ndt_fdie_bench(integrity bench/integrity_bench.cpp)
target_link_libraries(ins_ndt_fdie_bench_integrity PRIVATE ins_ndt_fdie_integrity)
ins_ndt_fdie_bench(ins_consistency bench/ins_gnss_filter_consistency.cpp)
target_link_libraries(ins_ndt_fdie_bench_ins_consistency PRIVATE ins_ndt_fdie_ins ins_ndt_fdie_sim)
ins_ndt_fdie_bench(ndt bench/ndt_bench.cpp bench/ndt_bench_report.cpp)
target_include_directories(ins_ndt_fdie_bench_ndt PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(ins_ndt_fdie_bench_ndt PRIVATE ins_ndt_fdie_ndt ${PCL_LIBRARIES})
ins_ndt_fdie_bench(ins_outage bench/ins_outage_bench.cpp)
target_link_libraries(ins_ndt_fdie_bench_ins_outage PRIVATE ins_ndt_fdie_io)
ins_ndt_fdie_bench(ins_urbannav bench/ins_urbannav_bench.cpp src/apps/command_line.cpp)
target_include_directories(ins_ndt_fdie_bench_ins_urbannav PRIVATE src/apps)
target_link_libraries(ins_ndt_fdie_bench_ins_urbannav PRIVATE ins_ndt_fdie_io ins_ndt_fdie_sim)
ins_ndt_fdie_bench(sim bench/sim_bench.cpp)
target_link_libraries(ins_ndt_fdie_bench_sim PRIVATE ins_ndt_fdie_sim)
ins_ndt_fdie_bench(ndt_sim bench/ndt_sim_bench.cpp bench/ndt_sim_report.cpp)
target_link_libraries(ins_ndt_fdie_bench_ndt_sim PRIVATE ins_ndt_fdie_sim)
add_dependencies(ins_ndt_fdie_bench_ndt_sim ins_ndt_fdie_ndt_matcher ins_ndt_fdie_ins_gnss_filter)
ins_ndt_fdie_bench(map bench/map_bench.cpp bench/map_bench_truth_run.cpp bench/map_bench_report.cpp)
target_link_libraries(ins_ndt_fdie_bench_map PRIVATE ins_ndt_fdie_map ins_ndt_fdie_sim)
add_dependencies(ins_ndt_fdie_bench_map ins_ndt_fdie_dynamic_map ins_ndt_fdie_ndt_matcher
  ins_ndt_fdie_ins_gnss_filter ins_ndt_fdie_fdie_arbitrator)
ins_ndt_fdie_bench(fdie bench/fdie_bench.cpp bench/fdie_bench_stats.cpp bench/fdie_bench_report.cpp
  bench/fdie_bench_nees_report.cpp bench/fdie_bench_scan_csv.cpp)
target_link_libraries(ins_ndt_fdie_bench_fdie PRIVATE ins_ndt_fdie_sim ins_ndt_fdie_ins)
add_dependencies(ins_ndt_fdie_bench_fdie ins_ndt_fdie_ndt_matcher ins_ndt_fdie_ins_gnss_filter
  ins_ndt_fdie_fdie_arbitrator)
# The fault matrix (bench faults) is a Python driver of sim, inject, run and their outputs.
get_filename_component(FAULT_MATRIX_SOURCE_DIR ${PROJECT_SOURCE_DIR} REALPATH)
configure_file(bench/fault_matrix.py
  ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/ins_ndt_fdie_bench_faults @ONLY)
install(DIRECTORY include/ins_ndt_fdie/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch_cfg maps DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---------------------------------------------------------------------------------------------
# Tests (gtest without ROS; python checks; rostest later)
# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  # The real path: the workspace reaches the sources through a symlink, and ../shared is
  # beside the real repository folder.
  get_filename_component(real_source_dir ${PROJECT_SOURCE_DIR} REALPATH)
  set(test_definitions
    INS_NDT_FDIE_SOURCE_DIR="${real_source_dir}"
    INS_NDT_FDIE_PROGRAM="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/ins_ndt_fdie")

  catkin_add_gtest(test_core
    test/unit/test_config.cpp
    test/unit/test_evaluation.cpp
    test/unit/test_evaluation_report.cpp
    test/unit/test_geodesy.cpp
    test/unit/test_odometry_drift.cpp
    test/unit/test_pose_timeline.cpp
    test/unit/test_sensor_source.cpp
    test/unit/test_stamp_jumps.cpp
    test/unit/test_config_malformed.cpp
    test/unit/test_trajectory.cpp
    test/unit/test_solution_files.cpp)
  # The gnss_only plugin's Params (header only) for the shipped-params check.
  target_include_directories(test_core PRIVATE plugins/gnss_only)
  target_link_libraries(test_core ins_ndt_fdie_core gtest_main)
  target_compile_definitions(test_core PRIVATE ${test_definitions})
  add_dependencies(test_core ins_ndt_fdie_gnss_only ins_ndt_fdie_ndt_matcher ins_ndt_fdie_ins_gnss_filter
    ins_ndt_fdie_fdie_arbitrator ins_ndt_fdie_dynamic_map ins_ndt_fdie_integrity_monitor)

  catkin_add_gtest(test_plugin_kernel test/unit/test_plugin_kernel.cpp
    test/unit/test_pipeline_graph.cpp test/unit/echo_plugin.cpp test/unit/relay_plugin.cpp)
  target_link_libraries(test_plugin_kernel ins_ndt_fdie_core gtest_main)
  target_compile_definitions(test_plugin_kernel PRIVATE ${test_definitions})
  add_dependencies(test_plugin_kernel ins_ndt_fdie_gnss_only)

  catkin_add_gtest(test_io test/unit/test_bag_source.cpp test/unit/test_rawlog_source.cpp
    test/unit/test_rawlog_written.cpp test/unit/test_rawlog_object_check.cpp
    test/unit/test_bag_index_check.cpp test/unit/test_velodyne_decoding.cpp
    test/unit/test_bag_bad_messages.cpp test/unit/test_bag_fault_injection.cpp)
  target_include_directories(test_io PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_io ins_ndt_fdie_io ${catkin_LIBRARIES} mrpt::obs bz2 gtest_main)
  target_compile_definitions(test_io PRIVATE ${test_definitions})

  catkin_add_gtest(test_pipeline test/unit/test_pipeline.cpp)
  target_include_directories(test_pipeline PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_pipeline ins_ndt_fdie_io ${catkin_LIBRARIES} gtest_main)
  target_compile_definitions(test_pipeline PRIVATE ${test_definitions})
  add_dependencies(test_pipeline ins_ndt_fdie_gnss_only ins_ndt_fdie)

  catkin_add_gtest(test_ndt test/unit/test_ndt_voxel_map.cpp test/unit/test_p2d_ndt.cpp
    test/unit/test_ndt_idm_scan_analysis.cpp test/unit/test_ndt_matcher_plugin.cpp
    test/unit/test_ndt_ground_rings.cpp test/unit/test_ndt_overlapping_grids.cpp
    test/unit/test_ndt_covariance_model.cpp test/unit/test_ndt_geometric_degeneracy.cpp
    test/unit/echo_plugin.cpp)
  target_link_libraries(test_ndt ins_ndt_fdie_ndt ins_ndt_fdie_io gtest_main)
  target_compile_definitions(test_ndt PRIVATE ${test_definitions})
  add_dependencies(test_ndt ins_ndt_fdie_ndt_matcher)

  catkin_add_gtest(test_simulator test/unit/test_simulator.cpp test/unit/test_reference_trajectory.cpp)
  target_link_libraries(test_simulator ins_ndt_fdie_sim gtest_main)
  target_compile_definitions(test_simulator PRIVATE ${test_definitions})

  catkin_add_gtest(test_gnss_faults test/unit/test_gnss_faults.cpp)
  target_link_libraries(test_gnss_faults ins_ndt_fdie_sim gtest_main)
  target_compile_definitions(test_gnss_faults PRIVATE ${test_definitions})

  catkin_add_gtest(test_sim_outputs test/unit/test_sim_source.cpp test/unit/test_sim_command.cpp
    test/unit/test_ins_urbannav.cpp)
  target_include_directories(test_sim_outputs PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_sim_outputs ins_ndt_fdie_sim ins_ndt_fdie_io gtest_main)
  target_compile_definitions(test_sim_outputs PRIVATE ${test_definitions})
  add_dependencies(test_sim_outputs ins_ndt_fdie ins_ndt_fdie_gnss_only ins_ndt_fdie_ins_gnss_filter
    ins_ndt_fdie_bench_ins_urbannav)

  catkin_add_gtest(test_ins_gnss_filter test/unit/ins_filter_test_support.cpp
    test/unit/test_strapdown.cpp test/unit/test_error_state_ekf.cpp test/unit/test_chi2_gate.cpp
    test/unit/test_ins_alignment.cpp test/unit/test_ins_bad_input.cpp
    test/unit/test_ins_constraints.cpp test/unit/test_ins_pose_rts.cpp
    test/unit/test_imu_generator.cpp
    test/unit/test_ins_gnss_vertical.cpp test/unit/test_pose_clones.cpp test/unit/test_noise_scale.cpp
    test/unit/test_lidar_motion_noise_scale.cpp test/unit/test_lockout_consensus.cpp
    test/unit/test_gnss_correlated_error.cpp
    test/unit/test_gnss_lockout_tracker.cpp test/unit/test_gnss_excluded_filter.cpp
    test/unit/test_measurement_latency.cpp)
  target_link_libraries(test_ins_gnss_filter ins_ndt_fdie_ins ins_ndt_fdie_sim gtest_main)
  target_compile_definitions(test_ins_gnss_filter PRIVATE ${test_definitions})
  add_dependencies(test_ins_gnss_filter ins_ndt_fdie_ins_gnss_filter)

  catkin_add_gtest(test_imu_faults test/unit/test_imu_faults.cpp)
  target_link_libraries(test_imu_faults ins_ndt_fdie_ins ins_ndt_fdie_sim gtest_main)

  catkin_add_gtest(test_fdie test/unit/test_mapping_fdi.cpp test/unit/test_odometry_fde.cpp
    test/unit/test_fdie_plugin.cpp)
  target_link_libraries(test_fdie ins_ndt_fdie_fdie gtest_main)
  target_compile_definitions(test_fdie PRIVATE ${test_definitions})
  add_dependencies(test_fdie ins_ndt_fdie_fdie_arbitrator)

  catkin_add_gtest(test_integrity test/unit/test_protection_levels.cpp
    test/unit/test_integrity_monitor.cpp test/unit/test_consistency_inflation.cpp)
  target_link_libraries(test_integrity ins_ndt_fdie_integrity gtest_main)
  target_compile_definitions(test_integrity PRIVATE ${test_definitions})
  add_dependencies(test_integrity ins_ndt_fdie_integrity_monitor)

  catkin_add_gtest(test_live_pipeline test/unit/test_live_pipeline.cpp)
  target_link_libraries(test_live_pipeline ins_ndt_fdie_sim gtest_main)
  target_compile_definitions(test_live_pipeline PRIVATE ${test_definitions})
  add_dependencies(test_live_pipeline ins_ndt_fdie_ins_gnss_filter)

  # The ROS face: message conversions (no master needed) and the rostests.
  catkin_add_gtest(test_ros_conversions test/ros/test_conversions.cpp
    test/ros/test_map_conversions.cpp)
  target_include_directories(test_ros_conversions PRIVATE src/ros)
  # ins_ndt_fdie_map: the plugin's OcTree -> OctomapBytes, the messages' source in the host.
  target_link_libraries(test_ros_conversions ins_ndt_fdie_ros_conversions ins_ndt_fdie_map
    gtest_main)
  # The split deployment's messages and plugin lists (hosted_plugins.cpp is ROS-free).
  catkin_add_gtest(test_split_deployment test/ros/test_split_deployment.cpp
    src/ros/hosted_plugins.cpp)
  target_include_directories(test_split_deployment PRIVATE src/ros)
  target_link_libraries(test_split_deployment ins_ndt_fdie_ros_conversions gtest_main)
  # The split deployment's ordering (PipelinePart) against the whole pipeline, without ROS
  # nodes: the parts' messages go through the PipelineEvent conversions.
  catkin_add_gtest(test_pipeline_parts test/ros/test_pipeline_parts.cpp)
  target_include_directories(test_pipeline_parts PRIVATE src/ros src/sim test/unit)
  target_link_libraries(test_pipeline_parts ins_ndt_fdie_ros_conversions ins_ndt_fdie_sim gtest_main)
  target_compile_definitions(test_pipeline_parts PRIVATE ${test_definitions})
  add_dependencies(test_pipeline_parts ins_ndt_fdie_ins_gnss_filter ins_ndt_fdie_ndt_matcher
    ins_ndt_fdie_fdie_arbitrator ins_ndt_fdie_integrity_monitor)

  # Every launch file passes roslaunch-check; the rostests start their own master.
  find_package(roslaunch REQUIRED)
  find_package(rostest REQUIRED)
  roslaunch_add_file_check(launch_cfg/launch/localization.launch)
  roslaunch_add_file_check(launch_cfg/launch/play_bag.launch IGNORE_UNSET_ARGS)
  roslaunch_add_file_check(launch_cfg/launch/localization_split.launch)
  roslaunch_add_file_check(launch_cfg/launch/split_nodelet.launch IGNORE_UNSET_ARGS)
  add_rostest(test/rostest/trajectory_equality.test
    DEPENDENCIES ins_ndt_fdie ins_ndt_fdie_nodelets)
  add_rostest(test/rostest/trajectory_equality_aided.test
    DEPENDENCIES ins_ndt_fdie ins_ndt_fdie_nodelets)
  add_rostest(test/rostest/bad_input.test DEPENDENCIES ins_ndt_fdie_nodelets)
  add_rostest(test/rostest/trajectory_equality_split.test
    DEPENDENCIES ins_ndt_fdie ins_ndt_fdie_nodelets)
  add_rostest(test/rostest/trajectory_equality_split_aided.test
    DEPENDENCIES ins_ndt_fdie ins_ndt_fdie_nodelets)
  add_rostest(test/rostest/trajectory_equality_looped.test
    DEPENDENCIES ins_ndt_fdie ins_ndt_fdie_nodelets)
  add_rostest(test/rostest/trajectory_equality_split_looped.test
    DEPENDENCIES ins_ndt_fdie ins_ndt_fdie_nodelets)
  # The dynamic map's topics and ~save_map; the latched octomap against the simulator's world.
  add_executable(check_octomap_overlap test/rostest/check_octomap_overlap.cpp)
  target_include_directories(check_octomap_overlap PRIVATE src/ros src/sim)
  target_link_libraries(check_octomap_overlap ins_ndt_fdie_ros_conversions ins_ndt_fdie_sim)
  set_target_properties(check_octomap_overlap PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  add_rostest(test/rostest/map_outputs.test
    DEPENDENCIES ins_ndt_fdie ins_ndt_fdie_nodelets check_octomap_overlap)
  add_rostest(test/rostest/map_outputs_split.test
    DEPENDENCIES ins_ndt_fdie ins_ndt_fdie_nodelets check_octomap_overlap)

  catkin_add_gtest(test_dynamic_map test/unit/test_occupancy_grid.cpp
    test/unit/test_map_quality.cpp test/unit/test_dynamic_map_plugin.cpp)
  target_link_libraries(test_dynamic_map ins_ndt_fdie_map gtest_main)
  target_compile_definitions(test_dynamic_map PRIVATE ${test_definitions})
  add_dependencies(test_dynamic_map ins_ndt_fdie_dynamic_map)
  # The Table 6 row (INS/GNSS+FI+NDT+FDI+FDE) on the smoke drive against INS/GNSS+FI.
  catkin_add_gtest(test_fdie_end_to_end test/unit/test_fdie_end_to_end.cpp)
  target_link_libraries(test_fdie_end_to_end ins_ndt_fdie_sim gtest_main)
  target_compile_definitions(test_fdie_end_to_end PRIVATE ${test_definitions})
  add_dependencies(test_fdie_end_to_end ins_ndt_fdie_ins_gnss_filter ins_ndt_fdie_ndt_matcher
    ins_ndt_fdie_fdie_arbitrator)

  # Python checks (independent recomputation of results, house rules), with JUnit output.
  catkin_run_tests_target(pytest python_checks pytest-python_checks.xml
    # One string: run_tests.py runs each list item as a command of its own.
    COMMAND "${PROJECT_SOURCE_DIR}/test/python/run_checks ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-python_checks.xml ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/ins_ndt_fdie"
    DEPENDENCIES ins_ndt_fdie ins_ndt_fdie_gnss_only)
endif()

include(fuzz/fuzz.cmake)
