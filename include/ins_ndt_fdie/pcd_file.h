/** @brief Reads and writes PCD point cloud files (ascii and binary, float fields) without PCL. */
#pragma once

#include <ins_ndt_fdie/types.h>

#include <string>

namespace ins_ndt_fdie {

/**
 * Reads x y z [intensity] [ring] [time] of an ascii or binary PCD (v0.7) into a LidarScan
 * (t = 0, has_point_time when a `time` field exists). Non-finite points are dropped.
 * Throws std::runtime_error naming the file on missing files, binary_compressed data or
 * missing x/y/z fields.
 */
LidarScan readPcdFile(const std::string& path);

/** Writes x y z intensity as a binary PCD. Throws on I/O failure. */
void writePcdFile(const std::string& path, const std::vector<LidarPoint>& points);

}  // namespace ins_ndt_fdie
