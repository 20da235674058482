/** @brief `ins_ndt_fdie sim`: a scenario to drive.bag, reference/segments CSV and world
 * PCD/OctoMap. */
#include "command_line.h"

#include <bag_writer.h>
#include <sim_source.h>

#include <ins_ndt_fdie/pcd_file.h>

#include <octomap/OcTree.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace ins_ndt_fdie::apps {
namespace {

namespace fs = std::filesystem;

const char* kSimUsage =
    "usage: ins_ndt_fdie sim --scenario S.yaml --out DIR [--quiet]\n"
    "  writes DIR/drive.bag (/imu/data, /gnss/fix, /gnss/vel, /velodyne_points, /tf_static;\n"
    "  lz4), DIR/reference.csv (body truth, 100 Hz), DIR/segments.csv (start_s,end_s,label in\n"
    "  UTC seconds), DIR/world.pcd and DIR/world.bt (the static world, OctoMap 0.4 m), and\n"
    "  with gnss.faults in the scenario DIR/faults.csv (start_s,end_s,type,east_m,north_m,up_m;\n"
    "  the bag holds the faulty fixes, reference.csv the truth)\n";

constexpr double kReferenceRate_hz = 100.0;
constexpr double kWorldPointSpacing_m = 0.25;           // below the OctoMap cell: closed surfaces
constexpr double kWorldMaxDistanceFromRoute_m = 100.0;  // the VLP-16's max range
constexpr double kOctomapResolution_m = 0.4;

struct SimSummary {
  size_t messages = 0, world_points = 0;
  double generation_s = 0.0;      ///< wall time of the bag generation
  double generation_cpu_s = 0.0;  ///< CPU time of the same (this process is single-threaded)
};

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/** Streams every message of the source into the bag, with a progress line every 10%. */
void writeBag(sim::SimSource& source, const fs::path& bag_path, bool quiet, SimSummary& summary) {
  BagWriter bag(bag_path.string());
  BagExtrinsics extrinsics;
  extrinsics.body_to_lidar = source.simulation().lidar().bodyToLidar();
  extrinsics.lidar_frame = source.simulation().lidar().params().frame_id;
  extrinsics.lever_arm_body_to_gnss_m =
      Eigen::Vector3d(source.gnssParams().lever_arm_body_to_gnss_m.data());
  const auto [t_begin, t_end] = source.timeSpan();
  bag.writeStaticTransforms(extrinsics, t_begin);
  int last_decile = 0;
  while (auto msg = source.next()) {
    bag.write(*msg);
    const double fraction = (stampOf(msg->payload) - t_begin) / std::max(t_end - t_begin, 1e-9);
    const int decile = static_cast<int>(std::floor(fraction * 10.0 + 1e-9));
    if (!quiet && decile > last_decile && decile <= 10) {
      std::cerr << "sim: " << decile * 10 << "% (" << source.sweepsEmitted() << " sweeps)\n";
      last_decile = decile;
    }
  }
  bag.close();
  summary.messages = bag.messagesWritten();
}

/** The static world as points (PCD) and as a ground-truth OctoMap. */
void writeWorld(const sim::Simulation& simulation, const fs::path& out, SimSummary& summary) {
  const std::vector<Eigen::Vector3f> points =
      simulation.staticWorldPoints(kWorldPointSpacing_m, kWorldMaxDistanceFromRoute_m);
  std::vector<LidarPoint> pcd(points.size());
  octomap::OcTree tree(kOctomapResolution_m);
  for (size_t i = 0; i < points.size(); ++i) {
    pcd[i].x = points[i].x(), pcd[i].y = points[i].y(), pcd[i].z = points[i].z();
    tree.updateNode(octomap::point3d(points[i].x(), points[i].y(), points[i].z()), true, true);
  }
  tree.updateInnerOccupancy();
  writePcdFile((out / "world.pcd").string(), pcd);
  if (!tree.writeBinary((out / "world.bt").string()))
    throw std::runtime_error((out / "world.bt").string() + ": cannot write the OctoMap");
  summary.world_points = points.size();
}

std::string summaryText(const sim::SimSource& source, const fs::path& out,
                        const SimSummary& summary) {
  const sim::GnssEpochCounts& gnss = source.gnssCounts();
  const double duration_s = source.simulation().duration();
  std::ostringstream s;
  s.precision(3);
  s << "scenario " << source.simulation().scenario().header.name << ": " << duration_s
    << " s simulated in " << summary.generation_s << " s wall, " << summary.generation_cpu_s
    << " s CPU (" << duration_s / std::max(summary.generation_s, 1e-9) << "x / "
    << duration_s / std::max(summary.generation_cpu_s, 1e-9) << "x real time)\n"
    << "  lidar: " << source.sweepsEmitted() << " sweeps, " << source.pointsEmitted() << " points\n"
    << "  gnss: " << gnss.epochs << " epochs, " << gnss.fixes << " fixes, " << gnss.outages
    << " outages, " << gnss.nlos << " NLOS"
    << (gnss.replayed ? ", " + std::to_string(gnss.replayed) + " from the recorded series" : "")
    << (gnss.faulted ? ", " + std::to_string(gnss.faulted) + " inside injected faults" : "") << "\n"
    << "  bag: " << (out / "drive.bag").string() << " (" << summary.messages << " messages, "
    << fs::file_size(out / "drive.bag") / 1e6 << " MB)\n"
    << "  world: " << summary.world_points << " points (world.pcd, world.bt)\n";
  return s.str();
}

int simulate(const CommandLine& cl) {
  const fs::path out = cl.get("out");
  fs::create_directories(out);
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = processCpuSeconds();
  sim::SimSourceOptions options;
  options.emit_no_fix = true;  // a receiver driver publishes NO_FIX during outages
  std::unique_ptr<sim::SimSource> source = sim::SimSource::fromFile(cl.get("scenario"), options);
  SimSummary summary;
  writeBag(*source, out / "drive.bag", cl.has("quiet"), summary);
  summary.generation_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  summary.generation_cpu_s = processCpuSeconds() - cpu_start;
  const sim::Simulation& simulation = source->simulation();
  writeTrajectoryCsv((out / "reference.csv").string(),
                     sim::truthReference(simulation, kReferenceRate_hz),
                     "truth of scenario " + simulation.scenario().header.name + " (body frame)");
  sim::writeSegmentsCsv((out / "segments.csv").string(), simulation);
  if (!source->gnssParams().faults.empty())
    sim::writeGnssFaultsCsv((out / "faults.csv").string(), source->gnssParams().faults,
                            simulation.scenario().header.start_time_s);
  writeWorld(simulation, out, summary);
  std::cout << summaryText(*source, out, summary);
  return 0;
}

}  // namespace

int simCommand(const std::vector<std::string>& args) {
  CommandLine cl("sim", kSimUsage);
  cl.option("scenario", true).option("out", true).flag("quiet");
  return runSubcommand("sim", kSimUsage, args, [&]() {
    cl.parse(args);
    return simulate(cl);
  });
}

}  // namespace ins_ndt_fdie::apps
