/**
 * @brief Fuzzes the MRPT rawlog reader on mutated rawlog files (plain or gzip): every
 * observation is read and decoded (IMU, GNSS, Velodyne). Documented errors are
 * std::runtime_errors; everything else is a finding.
 */
#include <ins_ndt_fdie/rawlog_source.h>

#include "fuzz_input_file.h"
#include "fuzz_target.h"

INS_NDT_FDIE_FUZZ_TARGET(rawlog) {
  const std::string path = ins_ndt_fdie::fuzz::writeInputFile(data, size, ".rawlog");
  try {
    ins_ndt_fdie::RawlogSource source(path);
    while (source.next()) {
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
