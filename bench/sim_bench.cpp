/** @brief Simulator benchmark: ray casting (grid vs brute force), sweep generation vs real time. */
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include <simulation.h>

using namespace ins_ndt_fdie::sim;

namespace {

/** CPU time of this thread: the "one core" figure, immune to other load on the machine. */
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Options {
  std::string scenario;
  std::string json_path;
  size_t stride = 1;              // every stride-th sweep is generated
  double azimuth_step_deg = 0.2;  // the figure: a VLP-16 at 10 Hz (0: the scenario's)
};

Options parseArgs(int argc, char** argv) {
  Options o;
#ifdef INS_NDT_FDIE_SOURCE_DIR
  o.scenario = std::string(INS_NDT_FDIE_SOURCE_DIR) + "/launch_cfg/scenarios/urban_loop.yaml";
#else
  o.scenario = "launch_cfg/scenarios/urban_loop.yaml";
#endif
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--stride") && i + 1 < argc) {
      o.stride = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--azimuth-step") && i + 1 < argc) {
      o.azimuth_step_deg = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) {
      o.json_path = argv[++i];
    } else {
      o.scenario = argv[i];
    }
  }
  return o;
}

/** VLP-16 ray directions of one sweep, in the sensor frame. */
std::vector<Eigen::Vector3d> sweepDirections(double azimuth_step_deg) {
  std::vector<Eigen::Vector3d> dirs;
  for (double az = 0.0; az < 360.0; az += azimuth_step_deg)
    for (double el : vlp16ElevationsDeg()) {
      const double a = -az * M_PI / 180.0, e = el * M_PI / 180.0;
      dirs.emplace_back(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    }
  return dirs;
}

/** Rays per CPU second over full sweeps of directions at `poses` sensor poses. */
double rayRate(const Simulation& sim, size_t poses, bool brute_force, size_t max_rays) {
  const auto dirs = sweepDirections(sim.scenario().lidar.azimuth_step_deg);
  size_t rays = 0, hits = 0;
  const double t0 = threadCpuSeconds();
  for (size_t k = 0; k < poses && rays < max_rays; ++k) {
    const Eigen::Isometry3d pose =
        sim.route().poseAt(sim.duration() * (k + 0.5) / poses) * sim.lidar().bodyToLidar();
    for (size_t i = 0; i < dirs.size() && rays < max_rays; ++i, ++rays) {
      Ray ray;
      ray.origin = pose.translation();
      ray.direction = pose.linear() * dirs[i];
      const double range = sim.scenario().lidar.max_range_m;
      hits += (brute_force ? sim.rayCaster().castBruteForce(ray, range)
                           : sim.rayCaster().cast(ray, range))
                  .valid();
    }
  }
  const double dt = threadCpuSeconds() - t0;
  std::fprintf(stderr, "  %s: %zu rays, %zu hits, %.2f s\n", brute_force ? "brute" : "grid", rays,
               hits, dt);
  return rays / dt;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parseArgs(argc, argv);
  double t = threadCpuSeconds();
  Scenario scenario = loadScenario(opt.scenario);
  if (opt.azimuth_step_deg > 0.0) scenario.lidar.azimuth_step_deg = opt.azimuth_step_deg;
  const Simulation sim(scenario);
  const double build_s = threadCpuSeconds() - t;

  const double grid_rays_per_s = rayRate(sim, 60, false, 2000000);
  const double brute_rays_per_s = rayRate(sim, 60, true, 20000);

  size_t rays = 0, points = 0, sweeps = 0;
  t = threadCpuSeconds();
  const auto wall0 = std::chrono::steady_clock::now();
  for (size_t k = 0; k < sim.sweepCount(); k += opt.stride, ++sweeps) {
    const SimulatedSweep sweep = sim.sweep(k);
    rays += sweep.rays_cast;
    points += sweep.scan.points.size();
  }
  const double sweep_cpu_s = threadCpuSeconds() - t;
  const double sweep_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double real_time_s = sweeps * sim.lidar().sweepPeriod();

  t = threadCpuSeconds();
  const auto reference = sim.referenceTrajectory(100.0);
  const double reference_s = threadCpuSeconds() - t;
  t = threadCpuSeconds();
  const auto world_points = sim.staticWorldPoints(0.5, 60.0);
  const double world_points_s = threadCpuSeconds() - t;

  std::printf("| %s (%.2f deg, %zu sweeps of %zu, %.1f s drive) | value |\n|---|---|\n",
              sim.scenario().header.name.c_str(), sim.scenario().lidar.azimuth_step_deg, sweeps,
              sim.sweepCount(), sim.duration());
  std::printf("| world: primitives / moving objects / grid cells | %zu / %zu / %zu |\n",
              sim.world().primitives.size(), sim.world().moving_objects.size(),
              sim.rayCaster().cellCount());
  std::printf("| build (world + grid + route + clearance check) | %.3f s |\n", build_s);
  std::printf("| ray casting, grid (rays/s, one core) | %.3g |\n", grid_rays_per_s);
  std::printf("| ray casting, brute force baseline (rays/s) | %.3g (grid x%.0f) |\n",
              brute_rays_per_s, grid_rays_per_s / brute_rays_per_s);
  std::printf("| sweep generation (rays/s incl. poses, noise, movers) | %.3g |\n",
              rays / sweep_cpu_s);
  std::printf("| sweep generation vs real time (CPU / wall) | x%.2f / x%.2f |\n",
              real_time_s / sweep_cpu_s, real_time_s / sweep_wall_s);
  std::printf("| points per sweep (mean) | %.0f |\n", double(points) / sweeps);
  std::printf("| reference trajectory 100 Hz (%zu states) | %.3f s |\n", reference.size(),
              reference_s);
  std::printf("| static world points 0.5 m within 60 m (%zu points) | %.3f s |\n",
              world_points.size(), world_points_s);
  if (!opt.json_path.empty()) {
    std::ofstream json(opt.json_path);
    json << "{\"scenario\": \"" << sim.scenario().header.name
         << "\", \"azimuth_step_deg\": " << sim.scenario().lidar.azimuth_step_deg
         << ", \"sweeps\": " << sweeps << ", \"grid_rays_per_s\": " << grid_rays_per_s
         << ", \"brute_force_rays_per_s\": " << brute_rays_per_s
         << ", \"sweep_rays_per_s\": " << rays / sweep_cpu_s
         << ", \"x_real_time_cpu\": " << real_time_s / sweep_cpu_s
         << ", \"x_real_time_wall\": " << real_time_s / sweep_wall_s
         << ", \"points_per_sweep\": " << double(points) / sweeps << "}\n";
  }
  return 0;
}
