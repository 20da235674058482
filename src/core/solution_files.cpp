/** @brief Solution epochs streamed to trajectory files. */
#include <ins_ndt_fdie/pipeline.h>
#include <ins_ndt_fdie/solution_files.h>

#include <filesystem>

namespace ins_ndt_fdie {

struct SolutionFiles::Files {
  Files(const std::string& csv, const std::string& tum, const std::string& name, const Datum& datum)
      : csv_writer(csv, "solution: " + name), tum_writer(tum, datum) {}
  TrajectoryCsvWriter csv_writer;
  TrajectoryTumWriter tum_writer;
  double last_time_s = 0.0;
  size_t rows = 0;
};

SolutionFiles::SolutionFiles(std::string output_dir, std::string primary_solution,
                             const Datum& datum)
    : output_dir_(std::move(output_dir)), primary_(std::move(primary_solution)), datum_(datum) {}

SolutionFiles::~SolutionFiles() = default;

std::string SolutionFiles::csvPath(const std::string& solution) const {
  const std::string stem = solution == primary_ ? "trajectory" : "trajectory_" + solution;
  return (std::filesystem::path(output_dir_) / (stem + ".csv")).string();
}

std::string SolutionFiles::tumPath(const std::string& solution) const {
  const std::string csv = csvPath(solution);
  return csv.substr(0, csv.size() - 4) + ".tum";
}

size_t SolutionFiles::rowsWritten(const std::string& solution) const {
  const auto it = files_.find(solution);
  return it == files_.end() ? 0 : it->second->rows;
}

void SolutionFiles::add(const NavSolution& epoch) {
  if (!datum_.isSet()) {
    waiting_.push_back(epoch);
    return;
  }
  if (!waiting_.empty()) {
    std::vector<NavSolution> waited;
    waited.swap(waiting_);
    for (const NavSolution& w : waited) write(w);
  }
  write(epoch);
}

void SolutionFiles::write(const NavSolution& epoch) {
  auto it = files_.find(epoch.solution);
  if (it == files_.end()) {
    auto files = std::make_unique<Files>(csvPath(epoch.solution), tumPath(epoch.solution),
                                         epoch.solution, datum_);
    it = files_.emplace(epoch.solution, std::move(files)).first;
  }
  Files& f = *it->second;
  if (f.rows > 0 && epoch.state.t <= f.last_time_s) return;  // keep time strictly increasing
  const TrajectoryRecord r = trajectoryRecordOf(epoch, datum_);
  f.csv_writer.write(r);
  f.tum_writer.write(r);
  f.last_time_s = epoch.state.t;
  ++f.rows;
}

std::vector<std::string> SolutionFiles::finish() {
  if (datum_.isSet() && !waiting_.empty()) {
    std::vector<NavSolution> waited;
    waited.swap(waiting_);
    for (const NavSolution& w : waited) write(w);
  }
  if (!datum_.isSet() && !waiting_.empty()) writeInMapFrame();
  std::vector<std::string> names;
  if (files_.count(primary_)) names.push_back(primary_);
  for (auto& [name, files] : files_) {
    files->csv_writer.close();
    files->tum_writer.close();
    if (name != primary_) names.push_back(name);
  }
  return names;
}

void SolutionFiles::writeInMapFrame() {
  std::map<std::string, std::unique_ptr<TrajectoryTumWriter>> writers;
  std::map<std::string, double> last_time_s;
  for (const NavSolution& epoch : waiting_) {
    auto& writer = writers[epoch.solution];
    if (!writer) writer = std::make_unique<TrajectoryTumWriter>(tumPath(epoch.solution));
    const auto last = last_time_s.find(epoch.solution);
    if (last != last_time_s.end() && epoch.state.t <= last->second) continue;  // as write()
    writer->writeInMapFrame(
        epoch.state.t, epoch.state.position_enu_m,
        epoch.has_attitude ? epoch.state.attitude : Eigen::Quaterniond::Identity());
    last_time_s[epoch.solution] = epoch.state.t;
  }
  waiting_.clear();
  if (writers.count(primary_)) map_frame_only_.push_back(primary_);
  for (auto& [name, writer] : writers) {
    writer->close();
    if (name != primary_) map_frame_only_.push_back(name);
  }
}

}  // namespace ins_ndt_fdie
