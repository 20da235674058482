/** @brief NDT benchmark: ours vs pcl::NormalDistributionsTransform, accuracy, time and basin. */
#include <pcl/io/pcd_io.h>  // first: PCL 1.13's registration headers rely on it
#include <pcl/registration/ndt.h>

#include "ndt_bench.h"
#include "ndt_bench_report.h"

#include <scan_analysis.h>
#include <sliding_window_ndt.h>
#include <voxel_filter.h>

#include <time.h>
#include <algorithm>
#include <chrono>
#include <deque>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>

namespace ins_ndt_fdie {
namespace {

constexpr int kPclMaxIterations = 100;

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/** Process CPU time [ms]: unlike wall time, barely affected by other jobs on a busy machine. */
double cpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

/** One registration from one start. */
struct Outcome {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  int iterations = 0;
  bool converged = false;
  std::string reason;
  double ms = 0.0;
};
using Registration = std::function<Outcome(const Eigen::Isometry3d& guess)>;

bool loadPcd(const std::string& path, PointCloudXYZ* points, pcl::PointCloud<pcl::PointXYZ>* raw) {
  if (pcl::io::loadPCDFile<pcl::PointXYZ>(path, *raw) != 0) return false;
  points->clear();
  for (const pcl::PointXYZ& p : raw->points) points->emplace_back(p.x, p.y, p.z);
  return true;
}

bool readMatrix(const std::string& path, Eigen::Isometry3d* pose) {
  std::ifstream in(path);
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i)
    if (!(in >> m(i / 4, i % 4))) return false;
  pose->matrix() = m;
  pose->linear() = Eigen::Quaterniond(m.topLeftCorner<3, 3>()).normalized().matrix();
  return true;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr toPcl(const PointCloudXYZ& points) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const Eigen::Vector3f& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return cloud;
}

MethodStats measure(const std::string& name, int threads, const Registration& registration,
                    int repeats, const Eigen::Isometry3d* reference) {
  MethodStats stats;
  stats.name = name;
  stats.threads = threads;
  std::vector<double> times, cpu_times;
  Outcome outcome;
  for (int r = 0; r < repeats; ++r) {
    const double cpu_start = cpuMs();
    outcome = registration(Eigen::Isometry3d::Identity());
    cpu_times.push_back(cpuMs() - cpu_start);
    times.push_back(outcome.ms);
  }
  std::sort(times.begin(), times.end());
  std::sort(cpu_times.begin(), cpu_times.end());
  stats.median_ms = times[times.size() / 2];
  stats.median_cpu_ms = cpu_times[cpu_times.size() / 2];
  stats.iterations = outcome.iterations;
  stats.converged = outcome.converged;
  stats.reason = outcome.reason;
  if (reference) {
    const Eigen::Isometry3d error = reference->inverse() * outcome.pose;
    stats.translation_error_m = error.translation().norm();
    stats.rotation_error_deg = Eigen::AngleAxisd(error.linear()).angle() * 180.0 / M_PI;
  }
  return stats;
}

/** Starts offset in translation (8 directions in the horizontal plane) and in yaw. */
std::vector<BasinStart> basinStarts(const Eigen::Isometry3d& reference) {
  std::vector<BasinStart> starts;
  for (double offset : {0.5, 1.0, 2.0, 3.0}) {
    for (int d = 0; d < 8; ++d) {
      const double a = d * M_PI / 4.0;
      Eigen::Isometry3d start = reference;
      start.translation() += offset * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
      starts.push_back({format("%.1f m", offset), start});
    }
  }
  for (double yaw_deg : {5.0, 10.0, 15.0}) {
    for (double sign : {1.0, -1.0}) {
      Eigen::Isometry3d start = reference;  // rotated about the source (sensor) origin
      start.linear() = Eigen::AngleAxisd(sign * yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()) *
                       reference.linear();
      starts.push_back({format("%.0f deg", yaw_deg), start});
    }
  }
  return starts;
}

BasinStats basin(const std::string& name, const Registration& registration,
                 const std::vector<BasinStart>& starts, const Eigen::Isometry3d& reference) {
  BasinStats stats;
  stats.name = name;
  for (const BasinStart& start : starts) {
    const Outcome outcome = registration(start.pose);
    const Eigen::Isometry3d error = reference.inverse() * outcome.pose;
    const bool success = error.translation().norm() < 0.1 &&
                         Eigen::AngleAxisd(error.linear()).angle() * 180.0 / M_PI < 0.5;
    stats.add(start.group, success, outcome.converged);
  }
  return stats;
}

/** `height_only`: per source point (empty: every point in full), see P2dNdt::align. */
Registration oursPure(SlidingWindowNdt* matcher, const PointCloudXYZ& source,
                      const std::vector<uint8_t>* height_only = nullptr) {
  static const std::vector<uint8_t> kNone;
  const std::vector<uint8_t>* flags = height_only ? height_only : &kNone;
  return [matcher, &source, flags](const Eigen::Isometry3d& guess) {
    const NdtResult r = matcher->alignPure(source, guess, *flags);
    return Outcome{r.pose, r.iterations, r.converged, r.reason, r.time_ms};
  };
}

Registration oursIdm(SlidingWindowNdt* matcher, const PointCloudXYZ& source,
                     const std::vector<uint8_t>* height_only = nullptr) {
  static const std::vector<uint8_t> kNone;
  const std::vector<uint8_t>* flags = height_only ? height_only : &kNone;
  return [matcher, &source, flags](const Eigen::Isometry3d& guess) {
    const NdtResult r = matcher->alignIdm(source, guess, *flags);
    return Outcome{r.pose, r.iterations, r.converged, r.reason, r.time_ms};
  };
}

using PclNdt = pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ>;
Registration pclNdt(PclNdt* ndt) {
  return [ndt](const Eigen::Isometry3d& guess) {
    pcl::PointCloud<pcl::PointXYZ> aligned;
    const auto start = Clock::now();
    ndt->align(aligned, guess.matrix().cast<float>());
    Outcome o;
    o.ms = msSince(start);
    o.pose.matrix() = ndt->getFinalTransformation().cast<double>();
    o.iterations = ndt->getFinalNumIteration();
    // pcl sets hasConverged() also when it stops at the iteration limit.
    o.converged = ndt->hasConverged() && o.iterations < kPclMaxIterations;
    o.reason = o.converged ? "converged" : "max_iterations";
    return o;
  };
}

SlidingWindowNdtParams oursParams(const NdtBenchOptions& options, int threads,
                                  int overlapping_grids = 1) {
  SlidingWindowNdtParams params;
  params.overlapping_grids = overlapping_grids;
  const double r = options.resolution_m;
  params.idm_resolutions_m = {4.0 * r, 2.0 * r, r};
  params.window_scans = 1;  // scan to scan, as pcl
  params.ndt.num_threads = threads;
  params.ndt.neighbour_search = options.neighbour_search;
  return params;
}

/**
 * One matcher step as the pipeline will run it, against a full 5-scan window: voxel filter of
 * the raw scan (map version at --voxel, matching version at `source_voxel_m`), selection rule,
 * registration (pure or IDM as chosen), window update (add one scan, drop the oldest).
 */
StepStats measureStep(const PointCloudXYZ& source_raw, const PointCloudXYZ& map_points,
                      double source_voxel_m, const NdtBenchOptions& options) {
  SlidingWindowNdtParams params = oursParams(options, 1);
  params.window_scans = 5;
  SlidingWindowNdt window(params);
  for (int k = 0; k < params.window_scans; ++k)
    window.addScan(map_points, Eigen::Isometry3d::Identity());
  StepStats stats;
  stats.source_voxel_m = source_voxel_m;
  std::vector<double> total, cpu, filter, analysis, align, update;
  for (int r = 0; r < std::max(3, options.repeats); ++r) {
    const double cpu_start = cpuMs();
    auto start = Clock::now();
    const PointCloudXYZ map_version = voxelDownsample(source_raw, options.voxel_m);
    const PointCloudXYZ matched = source_voxel_m == options.voxel_m
                                      ? map_version
                                      : voxelDownsample(source_raw, source_voxel_m);
    filter.push_back(msSince(start));
    start = Clock::now();
    const ScanAnalysis choice = analyzeScan(matched, ScanAnalysisParams());
    analysis.push_back(msSince(start));
    start = Clock::now();
    const NdtResult result =
        window.align(matched, Eigen::Isometry3d::Identity(), choice.use_idm, choice.ground);
    align.push_back(msSince(start));
    start = Clock::now();
    window.addScan(map_version, result.pose);
    update.push_back(msSince(start));
    total.push_back(filter.back() + analysis.back() + align.back() + update.back());
    cpu.push_back(cpuMs() - cpu_start);
    stats.points = matched.size();
    stats.used_idm = choice.use_idm;
    stats.reason = result.reason;
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  stats.median_ms = median(total);
  stats.median_cpu_ms = median(cpu);
  stats.filter_ms = median(filter);
  stats.analysis_ms = median(analysis);
  stats.align_ms = median(align);
  stats.window_update_ms = median(update);
  return stats;
}

}  // namespace

int runNdtBench(const NdtBenchOptions& options) {
  PointCloudXYZ target_raw, source_raw;
  pcl::PointCloud<pcl::PointXYZ> pcl_raw;
  if (!loadPcd(options.target_pcd, &target_raw, &pcl_raw) ||
      !loadPcd(options.source_pcd, &source_raw, &pcl_raw)) {
    std::cerr << "bench ndt: cannot read " << options.target_pcd << " / " << options.source_pcd
              << "\n";
    return 2;
  }
  Eigen::Isometry3d reference = Eigen::Isometry3d::Identity();
  const bool has_reference = !options.reference_txt.empty();
  if (has_reference && !readMatrix(options.reference_txt, &reference)) {
    std::cerr << "bench ndt: cannot read a 4x4 matrix from " << options.reference_txt << "\n";
    return 2;
  }
  BenchReport report;
  report.options = options;
  auto start = Clock::now();
  const PointCloudXYZ target = voxelDownsample(target_raw, options.voxel_m);
  const PointCloudXYZ source = voxelDownsample(source_raw, options.voxel_m);
  report.voxel_filter_ms = msSince(start) / 2.0;
  report.target_points = target.size();
  report.source_points = source.size();

  start = Clock::now();
  const ScanAnalysis analysis = analyzeScan(source, ScanAnalysisParams());
  report.analysis_ms = msSince(start);
  report.analysis = analysis;

  std::deque<SlidingWindowNdt> matchers;  // not movable: a deque never moves its elements
  for (int threads : {1, 2, options.threads}) {
    matchers.emplace_back(oursParams(options, threads));
    start = Clock::now();
    matchers.back().addScan(target, Eigen::Isometry3d::Identity());
    report.window_build_ms = msSince(start);  // all IDM levels
  }
  // ins_ndt_fdie* rows register as NdtMatcher does by default: the selection rule's ground
  // points height-only (ground_height_only). Beside them: every point in full (_all_full) and
  // the polish on 4 overlapping grids (_og4, 1 and 2 threads).
  std::deque<SlidingWindowNdt> overlap_matchers;  // not movable
  for (int threads : {1, 2}) {
    overlap_matchers.emplace_back(oursParams(options, threads, 4));
    overlap_matchers.back().addScan(target, Eigen::Isometry3d::Identity());
  }
  const std::vector<uint8_t>& ground = analysis.ground;
  start = Clock::now();
  NdtVoxelMapParams map_params;
  map_params.resolution_m = options.resolution_m;
  NdtVoxelMap(map_params).addScan(target, Eigen::Isometry3d::Identity());
  report.map_build_ms = msSince(start);

  // pcl_ndt: a step size that lets it converge (with its default 0.1 it stops 0.2 m short on
  // the outdoor pair, whatever the epsilon); pcl_ndt_default_step: as users run it.
  PclNdt pcl_ndt, pcl_default;
  for (PclNdt* ndt : {&pcl_ndt, &pcl_default}) {
    ndt->setResolution(options.resolution_m);
    ndt->setStepSize(ndt == &pcl_ndt ? options.pcl_step_m : 0.1);
    ndt->setTransformationEpsilon(options.pcl_epsilon);
    ndt->setMaximumIterations(kPclMaxIterations);
    start = Clock::now();
    ndt->setInputTarget(toPcl(target));
    report.pcl_target_ms = msSince(start);
    ndt->setInputSource(toPcl(source));
  }

  const Eigen::Isometry3d* ref = has_reference ? &reference : nullptr;
  const int repeats = std::max(1, options.repeats);
  auto load_average = [] {
    double load = -1.0;
    return getloadavg(&load, 1) == 1 ? load : -1.0;
  };
  report.load_before = load_average();
  report.methods.push_back(
      measure("ins_ndt_fdie", 1, oursPure(&matchers[0], source, &ground), repeats, ref));
  report.methods.push_back(
      measure("ins_ndt_fdie", 2, oursPure(&matchers[1], source, &ground), repeats, ref));
  if (options.threads != 1 && options.threads != 2) {
    report.methods.push_back(measure("ins_ndt_fdie", options.threads,
                                     oursPure(&matchers[2], source, &ground), repeats, ref));
  }
  report.methods.push_back(
      measure("ins_ndt_fdie_idm", 1, oursIdm(&matchers[0], source, &ground), repeats, ref));
  report.methods.push_back(
      measure("ins_ndt_fdie_all_full", 1, oursPure(&matchers[0], source), repeats, ref));
  report.methods.push_back(
      measure("ins_ndt_fdie_all_full_idm", 1, oursIdm(&matchers[0], source), repeats, ref));
  for (int threads : {1, 2}) {
    report.methods.push_back(measure("ins_ndt_fdie_og4", threads,
                                     oursPure(&overlap_matchers[threads - 1], source, &ground),
                                     repeats, ref));
  }
  report.methods.push_back(measure("ins_ndt_fdie_og4_idm", 1,
                                   oursIdm(&overlap_matchers[0], source, &ground), repeats, ref));
  report.methods.push_back(measure("pcl_ndt", 1, pclNdt(&pcl_ndt), std::min(repeats, 3), ref));
  report.methods.push_back(
      measure("pcl_ndt_default_step", 1, pclNdt(&pcl_default), std::min(repeats, 3), ref));

  for (double source_voxel_m : {options.voxel_m, 0.25, 0.5}) {
    report.steps.push_back(measureStep(source_raw, target, source_voxel_m, options));
  }
  report.load_after = load_average();

  if (options.basin && has_reference) {
    const std::vector<BasinStart> starts = basinStarts(reference);
    report.basins.push_back(
        basin("ins_ndt_fdie", oursPure(&matchers[0], source, &ground), starts, reference));
    report.basins.push_back(
        basin("ins_ndt_fdie_idm", oursIdm(&matchers[0], source, &ground), starts, reference));
    report.basins.push_back(
        basin("ins_ndt_fdie_all_full", oursPure(&matchers[0], source), starts, reference));
    report.basins.push_back(
        basin("ins_ndt_fdie_all_full_idm", oursIdm(&matchers[0], source), starts, reference));
    report.basins.push_back(basin(
        "ins_ndt_fdie_og4_idm", oursIdm(&overlap_matchers[0], source, &ground), starts, reference));
    report.basins.push_back(basin("pcl_ndt", pclNdt(&pcl_ndt), starts, reference));
    report.basins.push_back(basin("pcl_ndt_default_step", pclNdt(&pcl_default), starts, reference));
  }
  std::cout << markdownReport(report);
  if (!options.json_out.empty() && !writeJsonReport(report, options.json_out)) {
    std::cerr << "bench ndt: cannot write " << options.json_out << "\n";
    return 2;
  }
  return 0;
}

bool parseNdtBenchArgs(const std::vector<std::string>& args, NdtBenchOptions* o,
                       std::string* error) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (flag == "--no-basin") {
      o->basin = false;
      continue;
    }
    if (i + 1 >= args.size()) {
      *error = "missing value after " + flag;
      return false;
    }
    const std::string& value = args[++i];
    try {
      if (flag == "--target")
        o->target_pcd = value;
      else if (flag == "--source")
        o->source_pcd = value;
      else if (flag == "--reference")
        o->reference_txt = value;
      else if (flag == "--json")
        o->json_out = value;
      else if (flag == "--voxel")
        o->voxel_m = std::stod(value);
      else if (flag == "--resolution")
        o->resolution_m = std::stod(value);
      else if (flag == "--threads")
        o->threads = std::stoi(value);
      else if (flag == "--repeats")
        o->repeats = std::stoi(value);
      else if (flag == "--neighbours")
        o->neighbour_search = value;
      else if (flag == "--pcl-epsilon")
        o->pcl_epsilon = std::stod(value);
      else if (flag == "--pcl-step")
        o->pcl_step_m = std::stod(value);
      else {
        *error = "unknown flag " + flag;
        return false;
      }
    } catch (const std::exception&) {
      *error = "bad value for " + flag + ": " + value;
      return false;
    }
  }
  if (o->target_pcd.empty() || o->source_pcd.empty())
    *error = "--target and --source are required";
  else if (!(o->voxel_m > 0.0) || !(o->resolution_m >= 0.05) || o->threads < 1)
    *error = "--voxel, --resolution must be > 0 and --threads >= 1";
  else if (o->neighbour_search != "direct1" && o->neighbour_search != "direct7" &&
           o->neighbour_search != "direct27")
    *error = "--neighbours must be direct1, direct7 or direct27";
  return error->empty();
}

}  // namespace ins_ndt_fdie

#ifndef INS_NDT_FDIE_BENCH_NO_MAIN
int main(int argc, char** argv) {
  ins_ndt_fdie::NdtBenchOptions options;
  std::string error;
  if (!ins_ndt_fdie::parseNdtBenchArgs(std::vector<std::string>(argv + 1, argv + argc), &options,
                                       &error)) {
    std::cerr << "ndt_bench: " << error << "\n";
    return 1;
  }
  return ins_ndt_fdie::runNdtBench(options);
}
#endif
