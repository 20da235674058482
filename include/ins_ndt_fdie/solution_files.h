/** @brief Solution epochs written to trajectory files as they arrive (bounded memory on a long
 *  drive: `run` no longer holds every epoch for its end-of-run files). */
#pragma once

#include <ins_ndt_fdie/geodesy.h>
#include <ins_ndt_fdie/trajectory.h>
#include <ins_ndt_fdie/types.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/**
 * Writes each solution's epochs to DIR/trajectory.csv + .tum (the primary) and
 * DIR/trajectory_<name>.csv + .tum (the others) row by row, epochs not strictly later than the
 * solution's last written one skipped (as trajectoryOf does). Epochs that come before the datum
 * is set wait for it (a solution without a datum has no geodetic position). If the datum never
 * comes (a pipeline without GNSS, e.g. LiDAR odometry), finish() writes the waiting epochs to
 * the .tum files only, in the pipeline's map frame (no .csv: it is geodetic). `datum` is the
 * pipeline's shared handle.
 */
class SolutionFiles {
 public:
  SolutionFiles(std::string output_dir, std::string primary_solution, const Datum& datum);
  ~SolutionFiles();

  void add(const NavSolution& epoch);
  /** Closes every file (throws naming it if a write failed); returns the names of the solutions
   *  written with their geodetic .csv, the primary first, then the others by name. */
  std::vector<std::string> finish();
  /** After finish(): the solutions written to .tum in the map frame only (no datum), the
   *  primary first. */
  const std::vector<std::string>& writtenInMapFrame() const { return map_frame_only_; }

  /** DIR/<stem>.csv of a solution: "trajectory" for the primary, else "trajectory_<name>". */
  std::string csvPath(const std::string& solution) const;
  std::string tumPath(const std::string& solution) const;
  /** Rows written per solution. */
  size_t rowsWritten(const std::string& solution) const;
  /** Epochs waiting for the datum. */
  size_t waiting() const { return waiting_.size(); }

 private:
  struct Files;
  void write(const NavSolution& epoch);
  /** The waiting epochs, no datum having come: .tum in the map frame. */
  void writeInMapFrame();

  std::string output_dir_, primary_;
  Datum datum_;
  std::map<std::string, std::unique_ptr<Files>> files_;
  std::vector<NavSolution> waiting_;
  std::vector<std::string> map_frame_only_;
};

}  // namespace ins_ndt_fdie
