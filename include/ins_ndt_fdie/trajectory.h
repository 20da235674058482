/** @brief Trajectory records and their files: the reference CSV format of shared/data and TUM. */
#pragma once

#include <ins_ndt_fdie/geodesy.h>

#include <Eigen/Geometry>

#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/**
 * One epoch in the reference CSV format:
 * time_s,lat_deg,lon_deg,height_m,vel_east_mps,vel_north_mps,vel_up_mps,roll_deg,pitch_deg,heading_deg
 * Attitude is body FRD relative to NED. Unknown fields are NaN (written as `nan`).
 */
struct TrajectoryRecord {
  static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  double time_s = 0.0;
  Geodetic position;
  double vel_east_mps = kUnknown, vel_north_mps = kUnknown, vel_up_mps = kUnknown;
  double roll_deg = kUnknown, pitch_deg = kUnknown, heading_deg = kUnknown;
};

using Trajectory = std::vector<TrajectoryRecord>;

/** Reads a reference CSV; throws std::runtime_error naming the file and line on bad content. */
Trajectory readTrajectoryCsv(const std::string& path);
/** Writes a reference CSV with the header comment; throws on I/O failure. */
void writeTrajectoryCsv(const std::string& path, const Trajectory& trajectory,
                        const std::string& comment = "");

/** Writes a reference CSV row by row (a long drive's epochs need not be held in memory): the
 *  header at construction, each row as it comes; throws on I/O failure. */
class TrajectoryCsvWriter {
 public:
  TrajectoryCsvWriter(const std::string& path, const std::string& comment = "");
  void write(const TrajectoryRecord& record);
  /** Flushes and checks the stream; throws naming the file if a write failed. */
  void close();

 private:
  std::string path_;
  std::ofstream file_;
};

/** Writes TUM rows one by one (see writeTrajectoryTum); throws on I/O failure. */
class TrajectoryTumWriter {
 public:
  TrajectoryTumWriter(const std::string& path, const Datum& datum);
  /** Without a datum: rows in the pipeline's map frame (writeInMapFrame only). */
  explicit TrajectoryTumWriter(const std::string& path);
  void write(const TrajectoryRecord& record);
  /** A row as given: position in the map frame, attitude body FLU -> map. */
  void writeInMapFrame(double time_s, const Eigen::Vector3d& position,
                       const Eigen::Quaterniond& attitude);
  void close();

 private:
  std::string path_;
  Datum datum_;
  std::ofstream file_;
};

/** Writes TUM `t x y z qx qy qz qw`: ENU position in `datum`, quaternion body FLU -> ENU. */
void writeTrajectoryTum(const std::string& path, const Trajectory& trajectory, const Datum& datum);
/** Reads TUM into records (positions converted from `datum` ENU to geodetic). */
Trajectory readTrajectoryTum(const std::string& path, const Datum& datum);

}  // namespace ins_ndt_fdie
