# Fuzz harnesses (fuzz/fuzz_*.cpp). Normal build: test_fuzz_corpus replays every corpus through
# the harnesses. -DINS_NDT_FDIE_FUZZ=ON (clang): one libFuzzer program per harness, fuzz_NAME
# (scripts/fuzz builds and runs them).
set(fuzz_harnesses pointcloud2 velodyne rawlog bag navsatfix pipeline_yaml scenario_yaml
  params_yaml)
set(fuzz_link_libraries ins_ndt_fdie_io ins_ndt_fdie_sim ${catkin_LIBRARIES} mrpt::obs)
set(fuzz_plugin_modules ins_ndt_fdie_gnss_only ins_ndt_fdie_ins_gnss_filter
  ins_ndt_fdie_ndt_matcher ins_ndt_fdie_fdie_arbitrator)
get_filename_component(fuzz_source_dir ${PROJECT_SOURCE_DIR} REALPATH)

# What each libFuzzer program links (only what its harness calls: an instrumented build of
# every library is slow on a small machine; the decoders and readers need only the io library).
set(fuzz_libraries_pointcloud2 ins_ndt_fdie_io)
set(fuzz_libraries_velodyne ins_ndt_fdie_io mrpt::obs)
set(fuzz_libraries_rawlog ins_ndt_fdie_io mrpt::obs)
set(fuzz_libraries_bag ins_ndt_fdie_io)
set(fuzz_libraries_navsatfix ins_ndt_fdie_io)
set(fuzz_libraries_pipeline_yaml ins_ndt_fdie_core)
set(fuzz_libraries_scenario_yaml ins_ndt_fdie_sim)
set(fuzz_libraries_params_yaml ins_ndt_fdie_core)

if(INS_NDT_FDIE_FUZZ)
  foreach(harness ${fuzz_harnesses})
    add_executable(fuzz_${harness} fuzz/fuzz_${harness}.cpp)
    target_include_directories(fuzz_${harness} PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(fuzz_${harness} PRIVATE ${fuzz_libraries_${harness}} ${catkin_LIBRARIES})
    target_compile_definitions(fuzz_${harness} PRIVATE INS_NDT_FDIE_LIBFUZZER
      INS_NDT_FDIE_SOURCE_DIR="${fuzz_source_dir}")
    target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${harness} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  endforeach()
  add_dependencies(fuzz_params_yaml ${fuzz_plugin_modules})
elseif(CATKIN_ENABLE_TESTING)
  set(fuzz_sources)
  foreach(harness ${fuzz_harnesses})
    list(APPEND fuzz_sources fuzz/fuzz_${harness}.cpp)
  endforeach()
  catkin_add_gtest(test_fuzz_corpus fuzz/replay_corpus_test.cpp ${fuzz_sources})
  target_include_directories(test_fuzz_corpus PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_fuzz_corpus ${fuzz_link_libraries} gtest_main)
  target_compile_definitions(test_fuzz_corpus PRIVATE INS_NDT_FDIE_SOURCE_DIR="${fuzz_source_dir}")
  add_dependencies(test_fuzz_corpus ${fuzz_plugin_modules})

  # The seed maker: ins_ndt_fdie_fuzz_seeds SOURCE_DIR fuzz/corpus (run by hand, then commit).
  add_executable(ins_ndt_fdie_fuzz_seeds fuzz/make_seed_corpus.cpp)
  target_include_directories(ins_ndt_fdie_fuzz_seeds PRIVATE ${catkin_INCLUDE_DIRS} test/unit)
  target_link_libraries(ins_ndt_fdie_fuzz_seeds ins_ndt_fdie_io ${catkin_LIBRARIES} mrpt::obs mrpt::io
    mrpt::serialization)
  set_target_properties(ins_ndt_fdie_fuzz_seeds PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
