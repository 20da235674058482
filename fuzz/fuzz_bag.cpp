/**
 * @brief Fuzzes the bag reader on mutated bag files: open, list the topics, read every message
 * of the sensor roles. Documented errors (missing or unreadable bag, a bag that breaks part-way)
 * are std::runtime_errors; everything else is a finding.
 */
#include <ins_ndt_fdie/bag_source.h>

#include "fuzz_input_file.h"
#include "fuzz_target.h"

INS_NDT_FDIE_FUZZ_TARGET(bag) {
  const std::string path = ins_ndt_fdie::fuzz::writeInputFile(data, size, ".bag");
  ins_ndt_fdie::TopicMap topics;
  topics.topic_by_role = {{"imu", "/imu/data"},
                          {"gnss_fix", "/gnss/fix"},
                          {"gnss_velocity", "/gnss/vel"},
                          {"lidar", "/velodyne_points"}};
  try {
    ins_ndt_fdie::BagSource source(path, topics);
    while (source.next()) {
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
