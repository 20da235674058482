/**
 * @brief A check of a bag file's record lengths before rosbag reads it: rosbag allocates a
 * record of the length the file claims before it reads it, so one corrupt length would
 * allocate gigabytes (found by fuzz_bag).
 */
#pragma once

#include <string>

namespace ins_ndt_fdie {

/**
 * Walks the top-level records of a bag (format 2.0: header length, header, data length, data)
 * and returns "" when every length fits in the file and every field of every record header fits
 * in its header (or the file is not a 2.0 bag: rosbag's own checks decide), else what is wrong
 * and where. rosbag's header parser copies a field's claimed length unchecked (a read past its
 * buffer, found by fuzz_bag). A file cut inside its last record also fails
 * (rosbag cannot read a bag without its index anyway).
 */
std::string bagRecordLengthError(const std::string& path);

}  // namespace ins_ndt_fdie
