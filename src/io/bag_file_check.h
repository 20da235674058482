/**
 * @brief A check of a bag file before rosbag reads it: rosbag trusts the lengths, header fields
 * and index offsets the file claims, and allocates or reads what they say (fuzz_bag found
 * gigabyte allocations, a read past a header and a read at an index offset outside its chunk).
 */
#pragma once

#include <string>

namespace ins_ndt_fdie {

/**
 * Walks the records of a bag (format 2.0: header length, header, data length, data) and returns
 * "" when rosbag can read it as it claims to be, else what is wrong and where (or "" for a file
 * that is not a 2.0 bag: rosbag's own checks decide):
 * - every record length fits in the file and every field of every record header in its header;
 * - every chunk decompresses to the size its header gives, and the records inside it fit in it
 *   (with the same field check);
 * - every index data entry points at a message record of the chunk before it, every chunk info
 *   at a chunk, and the file header's index_pos at a record.
 * A file cut inside its last record also fails (rosbag cannot read a bag without its index
 * anyway). The chunks are read and decompressed once for this (the cost of a second read).
 */
std::string bagRecordLengthError(const std::string& path);

}  // namespace ins_ndt_fdie
