/** @brief Simulator tests: scenarios, ray casting, route truth, VLP-16 sweeps, determinism. */
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <simulation.h>
#include "test_paths.h"

using namespace ins_ndt_fdie::sim;
using ins_ndt_fdie::ConfigError;
using mrpt::containers::yaml;

namespace {

std::string scenarioPath(const std::string& name) {
  return ins_ndt_fdie::test::sourceDir() + "/launch_cfg/scenarios/" + name + ".yaml";
}

/** A straight road past a side wall towards a wall across the road; exact sensors. */
const char* kWallScenario = R"(
name: wall
seed: 3
world:
  procedural_blocks: false
  extra_boxes:
    - {center_m: [50.0, 8.0, 3.0], size_m: [100.0, 0.5, 6.0]}
    - {center_m: [110.0, 0.0, 4.0], size_m: [1.0, 100.0, 12.0]}
route:
  start_m: [0.0, 0.0]
  closed: false
  initial_static_s: 1.0
  max_longitudinal_accel_mps2: 2.0
  legs:
    - {to_m: [100.0, 0.0], type: open_sky}
lidar:
  range_noise_std_m: 0.0
  dropout_probability: 0.0
)";

Scenario scenarioFromText(const std::string& text) {
  return parseScenario(yaml::FromText(text), "test.yaml");
}

std::string errorOf(const std::string& text) {
  try {
    Simulation sim(scenarioFromText(text));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

World emptyWorld() {
  World w;
  w.include({-50, -50});
  w.include({50, 50});
  return w;
}

Ray rayFrom(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  Ray r;
  r.origin = o;
  r.direction = d.normalized();
  return r;
}

}  // namespace

TEST(SimWorldScenario, ShippedScenariosLoadAndBuild) {
  for (const std::string name : {"urban_loop", "smoke", "canyon", "canyon_urbannav", "feature_poor",
                                 "intersection_dynamic", "tunnel_height"}) {
    SCOPED_TRACE(name);
    const Simulation sim = Simulation::fromFile(scenarioPath(name));
    EXPECT_GT(sim.world().primitives.size(), 50u);
    EXPECT_GT(sim.sweepCount(), 100u);
    if (name == "smoke") {
      EXPECT_LE(sim.duration(), 30.0);
    }
    if (name == "urban_loop") {
      EXPECT_NEAR(sim.route().path().length(), 1500.0, 100.0);
    }
  }
}

TEST(SimWorldScenario, RejectsUnknownKeysNamingThem) {
  const std::string base = kWallScenario;
  EXPECT_TRUE(contains(errorOf(base + "wrold: {}\n"), "wrold"));
  const std::string in_lidar = errorOf(std::string(kWallScenario) + "  rate_hzz: 10\n");
  EXPECT_TRUE(contains(in_lidar, "rate_hzz") && contains(in_lidar, "lidar")) << in_lidar;
  std::string leg = base;
  leg.replace(leg.find("type: open_sky"), 14, "tpye: open_sky");
  const std::string in_leg = errorOf(leg);
  EXPECT_TRUE(contains(in_leg, "route.legs[0]") && contains(in_leg, "tpye")) << in_leg;
}

TEST(SimWorldScenario, RejectsNegativeRateNamingTheKey) {
  const std::string e = errorOf(std::string(kWallScenario) + "  rate_hz: -10\n");
  EXPECT_TRUE(contains(e, "rate_hz") && contains(e, "lidar")) << e;
}

TEST(SimWorldScenario, RejectsRouteThroughABuildingNamingThePlace) {
  const std::string blocked =
      std::string(kWallScenario)
          .replace(std::string(kWallScenario).find("    - {center_m: [110.0"), 0,
                   "    - {center_m: [60.0, 0.0, 2.0], size_m: [10.0, 10.0, 4.0]}\n");
  const std::string e = errorOf(blocked);
  EXPECT_TRUE(contains(e, "world.extra_boxes[1]") && contains(e, "route.legs[0]") &&
              contains(e, "s = "))
      << e;
  // A procedural route cutting diagonally through a block hits a building.
  const std::string diagonal = errorOf(R"(
route:
  start_m: [0.0, 0.0]
  closed: false
  legs:
    - {to_m: [110.0, 110.0], type: canyon}
)");
  EXPECT_TRUE(contains(diagonal, "passes through 'building")) << diagonal;
}

TEST(SimWorldScenario, SameSeedSameWorldOtherSeedOtherWorld) {
  Scenario s = loadScenario(scenarioPath("urban_loop"));
  const World a = buildWorld(s), b = buildWorld(s);
  ASSERT_EQ(a.primitives.size(), b.primitives.size());
  for (size_t i = 0; i < a.primitives.size(); ++i)
    ASSERT_EQ(a.primitives[i].center_m, b.primitives[i].center_m);
  s.header.seed += 1;
  const World c = buildWorld(s);
  EXPECT_TRUE(c.primitives.size() != a.primitives.size() ||
              c.primitives[10].center_m != a.primitives[10].center_m);
}

TEST(SimWorldPoints, StaticWorldSamplesAreOnSurfacesNearTheRoute) {
  const Simulation sim = Simulation::fromFile(scenarioPath("smoke"));
  const auto points = sim.staticWorldPoints(0.5, 60.0);
  ASSERT_GT(points.size(), 10000u);
  size_t above_ground = 0;
  for (const auto& p : points) {
    ASSERT_TRUE(p.allFinite());
    if (p.z() > 1.0) ++above_ground;
  }
  EXPECT_GT(above_ground, points.size() / 10);
}

TEST(SimRayCasterPrimitives, KnownDistancesAndNormals) {
  World w = emptyWorld();
  w.add(makeBox({10, 0, 0}, {2, 2, 2}, 0.0, 0.5f, Category::kWall), "box");
  w.add(makeBox({0, -10, 0}, {2, 2, 2}, M_PI / 4, 0.5f, Category::kWall), "yawed box");
  w.add(makeCylinder({0, 5, -1}, 1.0, 2.0, 0.5f, Category::kPole), "cylinder");
  w.add(makeSphere({0, 0, 10}, 2.0, 0.5f, Category::kCrown), "sphere");
  const RayCaster caster(w);
  const Eigen::Vector3d o(0, 0, 0);
  Hit h = caster.cast(rayFrom(o, {1, 0, 0}), 100);
  EXPECT_NEAR(h.t, 9.0, 1e-12);
  EXPECT_EQ(h.primitive_id, 0);
  EXPECT_NEAR(h.normal.x(), -1.0, 1e-12);
  h = caster.cast(rayFrom(o, {0, -1, 0}), 100);  // meets the 45-degree box at its edge
  EXPECT_NEAR(h.t, 10.0 - std::sqrt(2.0), 1e-9);
  h = caster.cast(rayFrom(o, {0, 1, 0}), 100);
  EXPECT_NEAR(h.t, 4.0, 1e-12);
  EXPECT_NEAR(h.normal.y(), -1.0, 1e-12);
  h = caster.cast(rayFrom({0, 5, 3}, {0, 0, -1}), 100);  // the cylinder's top cap
  EXPECT_NEAR(h.t, 2.0, 1e-12);
  EXPECT_EQ(h.primitive_id, 2);
  h = caster.cast(rayFrom({0.5, 0, 0}, {0, 0, 1}), 100);
  EXPECT_NEAR(h.t, 10.0 - std::sqrt(4.0 - 0.25), 1e-12);
  h = caster.cast(rayFrom({0, 0, 2}, {1, 1, -1}), 100);  // flat terrain at z = 0
  EXPECT_EQ(h.primitive_id, Hit::kGround);
  EXPECT_NEAR(h.t, 2.0 * std::sqrt(3.0), 1e-6);
  h = caster.cast(rayFrom({10, 0, 0}, {0, 0, 1}), 100);  // from inside the box: not seen
  EXPECT_FALSE(h.valid());
  h = caster.cast(rayFrom({0, 0, 3}, {-1, 0, 0.01}), 50);  // nothing within the range
  EXPECT_FALSE(h.valid());
}

TEST(SimRayCasterPrimitives, TerrainHitsLieOnTheSlopedTerrain) {
  Scenario s = scenarioFromText(kWallScenario);
  s.world.ground_ramps.push_back({"x", 40.0, 5.0, 60.0});
  World w = buildWorld(s);
  const RayCaster caster(w);
  for (double elevation_deg : {-2.0, -5.0, -10.0, -15.0}) {
    const double e = elevation_deg * M_PI / 180;
    const Hit h = caster.cast(rayFrom({0, 0, 2}, {std::cos(e), 0, std::sin(e)}), 200);
    ASSERT_EQ(h.primitive_id, Hit::kGround);
    const Eigen::Vector3d p(h.t * std::cos(e), 0.0, 2.0 + h.t * std::sin(e));
    EXPECT_NEAR(p.z(), w.ground.terrainHeight(p.x(), p.y()), 1e-5);
  }
}

TEST(SimRayCasterGrid, EqualsBruteForceOnRandomRays) {
  const Simulation sim = Simulation::fromFile(scenarioPath("urban_loop"));
  const RayCaster& caster = sim.rayCaster();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  size_t compared = 0, hits = 0, grazing = 0;
  for (int i = 0; i < 20000; ++i) {
    const double t = u(rng) * sim.duration();
    const Eigen::Vector3d o = sim.route().stateAt(t).position_enu_m + Eigen::Vector3d(0, 0, 1.2);
    const double az = 2 * M_PI * u(rng), el = (u(rng) * 40.0 - 25.0) * M_PI / 180.0;
    const Ray ray =
        rayFrom(o, {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)});
    const Hit grid = caster.cast(ray, 100.0), brute = caster.castBruteForce(ray, 100.0);
    ++compared;
    const bool same =
        grid.valid() == brute.valid() && (!grid.valid() || std::abs(grid.t - brute.t) < 1e-4);
    // A ray skimming the terrain (< 6 deg) may touch it between the grid's samples: the
    // brute force marches in 5 cm steps, the grid checks column exits. Counted, bounded.
    if (!same && brute.primitive_id == Hit::kGround &&
        std::abs(brute.normal.dot(ray.direction)) < 0.1) {
      ++grazing;
      continue;
    }
    ASSERT_EQ(grid.valid(), brute.valid()) << "ray " << i;
    if (!grid.valid()) continue;
    ++hits;
    ASSERT_NEAR(grid.t, brute.t, 1e-4) << "ray " << i;
    if (std::abs(grid.t - brute.t) > 1e-9 || grid.primitive_id == Hit::kGround)
      continue;  // coincident faces of touching solids may resolve either way
    EXPECT_EQ(grid.primitive_id, brute.primitive_id) << "ray " << i;
  }
  EXPECT_GT(hits, compared / 2);
  EXPECT_LT(grazing, compared / 1000);
}

TEST(SimRoute, PathIsContinuousAndClosed) {
  const Simulation sim = Simulation::fromFile(scenarioPath("urban_loop"));
  const RoutePath& path = sim.route().path();
  EXPECT_LT((path.at(path.length() - 1e-9).xy_m - path.at(0.0).xy_m).norm(), 1e-6);
  for (double s = 0.0; s < path.length(); s += 0.1) {  // unit speed: steps of 0.1 m
    const double step = (path.at(s + 0.1).xy_m - path.at(s).xy_m).norm();
    ASSERT_NEAR(step, 0.1, 1e-4) << "s = " << s;
  }
}

TEST(SimRoute, MotionRespectsLimitsStopsAndStartsAtRest) {
  const Simulation sim = Simulation::fromFile(scenarioPath("urban_loop"));
  const Route& route = sim.route();
  double max_speed = 0, max_lateral = 0, max_longitudinal = 0, stopped_s = 0;
  for (double t = 0; t <= route.duration(); t += 0.05) {
    const VehicleState st = route.stateAt(t);
    const Eigen::Vector3d forward = st.attitude * Eigen::Vector3d::UnitX();
    max_speed = std::max(max_speed, st.speed_mps);
    const Eigen::Vector3d a = st.acceleration_enu_mps2;
    max_longitudinal = std::max(max_longitudinal, std::abs(a.dot(forward)));
    max_lateral = std::max(max_lateral, (a - a.dot(forward) * forward).head<2>().norm());
    if (t > 11.0 && t < route.duration() - 6.0 && st.speed_mps < 1e-6) stopped_s += 0.05;
  }
  EXPECT_LE(max_speed, 15.0 + 1e-9);
  EXPECT_LE(max_lateral, 2.0 + 0.05);
  EXPECT_LE(max_longitudinal, 1.2 + 0.05);
  EXPECT_NEAR(stopped_s, 2 * 6.0, 0.2);  // two intersection_dynamic stops
  EXPECT_LT(route.stateAt(0).speed_mps, 1e-12);
  EXPECT_LT(route.stateAt(route.duration()).speed_mps, 1e-12);
}

TEST(SimRoute, IntegratedAccelerationAndRatesReproduceThePose) {
  const Simulation sim = Simulation::fromFile(scenarioPath("urban_loop"));
  const Route& route = sim.route();
  const double t0 = 40.0, t1 = 100.0, h = 0.005;  // 60 s through turns, a stop and slopes
  VehicleState start = route.stateAt(t0);
  Eigen::Vector3d p = start.position_enu_m, v = start.velocity_enu_mps;
  Eigen::Quaterniond q = start.attitude;
  const auto qdot = [](const Eigen::Quaterniond& q, const Eigen::Vector3d& w) {
    Eigen::Quaterniond d = q * Eigen::Quaterniond(0, w.x(), w.y(), w.z());
    d.coeffs() *= 0.5;
    return d;
  };
  for (double t = t0; t < t1 - 1e-9; t += h) {
    const VehicleState a = route.stateAt(t), m = route.stateAt(t + 0.5 * h),
                       b = route.stateAt(t + h);
    // Simpson for v and for p (p uses the exact quadratic-in-time form of the Simpson rule).
    p += h * v + h * h / 6.0 * (a.acceleration_enu_mps2 + 2.0 * m.acceleration_enu_mps2);
    v += h / 6.0 *
         (a.acceleration_enu_mps2 + 4.0 * m.acceleration_enu_mps2 + b.acceleration_enu_mps2);
    // RK4 on the attitude quaternion with the body rates.
    const auto k1 = qdot(q, a.angular_rate_body_radps);
    Eigen::Quaterniond q2(q.coeffs() + 0.5 * h * k1.coeffs());
    const auto k2 = qdot(q2, m.angular_rate_body_radps);
    Eigen::Quaterniond q3(q.coeffs() + 0.5 * h * k2.coeffs());
    const auto k3 = qdot(q3, m.angular_rate_body_radps);
    Eigen::Quaterniond q4(q.coeffs() + h * k3.coeffs());
    const auto k4 = qdot(q4, b.angular_rate_body_radps);
    q.coeffs() += h / 6.0 * (k1.coeffs() + 2 * k2.coeffs() + 2 * k3.coeffs() + k4.coeffs());
    q.normalize();
  }
  const VehicleState end = route.stateAt(t1);
  EXPECT_LT((p - end.position_enu_m).norm(), 0.01);
  EXPECT_LT((v - end.velocity_enu_mps).norm(), 1e-3);
  EXPECT_LT(q.angularDistance(end.attitude), 1e-5);
}

TEST(SimRoute, SegmentsMatchTheirEnvironment) {
  const Simulation sim = Simulation::fromFile(scenarioPath("urban_loop"));
  const auto segments = sim.segments();
  ASSERT_EQ(segments.size(), 10u);
  EXPECT_EQ(segments.front().t_start_s, 0.0);
  EXPECT_EQ(segments.back().t_end_s, sim.duration());
  const RayCaster& caster = sim.rayCaster();
  const auto category = [&](const Hit& h) {
    if (h.primitive_id < 0) return Category::kOther;
    return static_cast<Category>(sim.world().primitives[h.primitive_id].category);
  };
  // The environment each label promises, checked at 20 instants of each segment.
  const auto environment_matches = [&](const std::string& label, double t) {
    const VehicleState st = sim.route().stateAt(t);
    const Eigen::Vector3d o = st.position_enu_m + Eigen::Vector3d(0, 0, 1.5);
    const Eigen::Vector3d left = st.attitude * Eigen::Vector3d::UnitY();
    const Eigen::Vector3d lift(0, 0, 1.5);  // 56 degrees up: only tall walls block it
    const Hit up = caster.cast(rayFrom(o, {0, 0, 1}), 200);
    if (label == "canyon")
      return caster.cast(rayFrom(o, left + lift), 200).valid() &&
             caster.cast(rayFrom(o, -left + lift), 200).valid();
    if (label == "tunnel") return up.valid() && up.t < 6.0 && category(up) == Category::kTunnel;
    if (label == "feature_poor")
      return !up.valid() && category(caster.cast(rayFrom(o, left), 50)) != Category::kBuilding &&
             category(caster.cast(rayFrom(o, -left), 50)) != Category::kBuilding;
    return !up.valid();  // open_sky, intersection_dynamic: the sky straight up is free
  };
  for (size_t i = 0; i < segments.size(); ++i) {
    const Segment& seg = segments[i];
    SCOPED_TRACE(seg.label);
    if (i > 0) {
      EXPECT_DOUBLE_EQ(seg.t_start_s, segments[i - 1].t_end_s);
    }
    int matches = 0;
    const double span_s = seg.t_end_s - seg.t_start_s;
    for (int k = 0; k < 20; ++k)
      matches += environment_matches(seg.label, seg.t_start_s + (k + 0.5) / 20 * span_s);
    // Canyons and tunnels open at intersections and at the bridge.
    EXPECT_GE(matches, seg.label == "canyon" || seg.label == "tunnel" ? 12 : 18);
  }
}

TEST(SimVlp16, BeamElevationsEqualTheMrptCalibration) {
  const std::string file =
      "/usr/share/mrpt/config_files/rawlog-grabber/velodyne_default_calib_VLP-16.xml";
  if (!ins_ndt_fdie::test::exists(file)) GTEST_SKIP() << "no MRPT calibration file " << file;
  const auto from_file = readMrptCalibrationElevationsDeg(file);
  ASSERT_EQ(from_file.size(), 16u);
  for (size_t i = 0; i < 16; ++i) EXPECT_DOUBLE_EQ(vlp16ElevationsDeg()[i], from_file[i]);
  for (size_t i = 0; i < 16; ++i)  // ring = elevation rank, 0 the lowest
    EXPECT_DOUBLE_EQ(vlp16ElevationsDeg()[i], -15.0 + 2.0 * vlp16RingOfLaser()[i]);
}

TEST(SimVlp16, EchoDetectionFollowsTheRangeSquaredLaw) {
  // 10 % reflectivity head-on: detected exactly up to the configured range.
  EXPECT_TRUE(echoDetectable(79.99, 0.1, 1.0, 80.0));
  EXPECT_FALSE(echoDetectable(80.01, 0.1, 1.0, 80.0));
  // 40 % reflectivity: twice the range (power x4); at 60 deg incidence sqrt(0.5) of that.
  EXPECT_TRUE(echoDetectable(159.9, 0.4, 1.0, 80.0));
  EXPECT_FALSE(echoDetectable(160.1, 0.4, 1.0, 80.0));
  EXPECT_TRUE(echoDetectable(113.0, 0.4, 0.5, 80.0));
  EXPECT_FALSE(echoDetectable(113.2, 0.4, 0.5, 80.0));
  // Asphalt (0.18) seen by the -3 deg beam from 1.9 m: hit at 36 m, cos = sin 3 deg: no echo.
  EXPECT_FALSE(echoDetectable(36.3, 0.18, std::sin(3.0 * M_PI / 180.0), 80.0));
  EXPECT_TRUE(echoDetectable(1000.0, 0.01, 0.01, 0.0));  // model off
}

TEST(SimVlp16, WeakEchoesAreNotReturned) {
  Scenario with = loadScenario(scenarioPath("smoke"));
  Scenario without = with;
  without.lidar.range_at_10pct_reflectivity_m = 0.0;
  const SimulatedSweep a = Simulation(with).sweep(60), b = Simulation(without).sweep(60);
  EXPECT_EQ(a.rays_cast, b.rays_cast);
  EXPECT_LT(a.scan.points.size(), b.scan.points.size());
  EXPECT_GT(a.scan.points.size(), b.scan.points.size() / 2);
  double farthest_a = 0.0, farthest_b = 0.0;
  auto range2 = [](const ins_ndt_fdie::LidarPoint& p) {
    return double(p.x) * p.x + double(p.y) * p.y;
  };
  for (const auto& p : a.scan.points) farthest_a = std::max(farthest_a, range2(p));
  for (const auto& p : b.scan.points) farthest_b = std::max(farthest_b, range2(p));
  EXPECT_LE(farthest_a, farthest_b);
}

TEST(SimVlp16, PointTimeIncreasesWithAzimuthAcrossOneSweep) {
  const Simulation sim = Simulation::fromFile(scenarioPath("smoke"));
  const SimulatedSweep sweep = sim.sweep(100);
  ASSERT_GT(sweep.scan.points.size(), 5000u);
  const double start_deg = sim.scenario().lidar.sweep_start_azimuth_deg;
  float last_time = -1.f;
  double last_azimuth = -1.0;
  for (const auto& p : sweep.scan.points) {
    ASSERT_GE(p.time_offset_s, last_time);
    ASSERT_LT(p.time_offset_s, 0.1f);
    ASSERT_LE(p.ring, 15);
    ASSERT_TRUE(p.intensity >= 0.f && p.intensity <= 255.f);
    // Clockwise azimuth from the sweep start, in [0, 360).
    double az = -std::atan2(p.y, p.x) * 180.0 / M_PI - start_deg;
    az = std::fmod(az + 720.0, 360.0);
    if (az > 359.9) az -= 360.0;  // the very first column, rounding
    ASSERT_GE(az, last_azimuth - 0.01);
    last_azimuth = std::max(last_azimuth, az);
    last_time = p.time_offset_s;
  }
  EXPECT_GT(last_azimuth, 350.0);
}

TEST(SimVlp16, StaticWallUndistortedWithTrueMotionLandsOnTheWall) {
  const Simulation sim(scenarioFromText(kWallScenario));
  const Route& route = sim.route();
  const Eigen::Isometry3d body_to_lidar = sim.lidar().bodyToLidar();
  // Mid-route, at full speed (~10 m/s) and 60 m from the wall across the road.
  const size_t first = static_cast<size_t>(route.speedProfile().timeAtS(50.0) * 10);
  ASSERT_GT(route.stateAt(first * 0.1).speed_mps, 8.0);
  for (size_t k = first; k < first + 2; ++k) {
    const SimulatedSweep sweep = sim.sweep(k);
    const Eigen::Isometry3d start = route.poseAt(sweep.scan.t) * body_to_lidar;
    double worst_deskewed = 0, worst_undistorted = 0, worst_naive = 0;
    size_t on_walls[2] = {0, 0};
    for (size_t i = 0; i < sweep.scan.points.size(); ++i) {
      const int32_t wall = sweep.hit_ids[i];
      if (wall != 0 && wall != 1) continue;
      ++on_walls[wall];
      // Distance to the wall's face: side wall y = 7.75, wall across the road x = 109.5.
      const auto off_wall = [wall](const Eigen::Vector3d& p) {
        return wall == 0 ? std::abs(p.y() - 7.75) : std::abs(p.x() - 109.5);
      };
      const auto& pt = sweep.scan.points[i];
      const Eigen::Vector3d local(pt.x, pt.y, pt.z);
      const Eigen::Isometry3d at_fire =
          route.poseAt(sweep.scan.t + pt.time_offset_s) * body_to_lidar;
      const auto& u = sweep.undistorted.points[i];
      worst_deskewed = std::max(worst_deskewed, off_wall(at_fire * local));
      worst_undistorted =
          std::max(worst_undistorted, off_wall(start * Eigen::Vector3d(u.x, u.y, u.z)));
      worst_naive = std::max(worst_naive, off_wall(start * local));
    }
    EXPECT_GT(on_walls[0], 1000u);
    EXPECT_GT(on_walls[1], 100u);
    EXPECT_LT(worst_deskewed, 0.01);
    EXPECT_LT(worst_undistorted, 0.01);
    EXPECT_GT(worst_naive, 0.3);  // the distortion is real: ~1 m per sweep at 10 m/s
  }
}

TEST(SimVlp16, MovingObjectsAppearAtDynamicIntersections) {
  const Simulation sim = Simulation::fromFile(scenarioPath("intersection_dynamic"));
  size_t dynamic_points = 0;
  for (size_t k = 0; k < sim.sweepCount(); k += 50)
    for (int32_t id : sim.sweep(k).hit_ids) dynamic_points += id >= RayCaster::kDynamicIdOffset;
  EXPECT_GT(dynamic_points, 100u);
}

/** Field by field: LidarPoint has padding bytes, which memcmp would compare too. */
bool samePoints(const std::vector<ins_ndt_fdie::LidarPoint>& a,
                const std::vector<ins_ndt_fdie::LidarPoint>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].z != b[i].z ||
        a[i].intensity != b[i].intensity || a[i].ring != b[i].ring ||
        a[i].time_offset_s != b[i].time_offset_s)
      return false;
  return true;
}

TEST(SimVlp16, SameSeedSameSweepOtherSeedOtherNoise) {
  Scenario s = loadScenario(scenarioPath("smoke"));
  const Simulation a(s), b(s);
  const SimulatedSweep sa = a.sweep(120), sb = b.sweep(120);
  ASSERT_EQ(sa.scan.points.size(), sb.scan.points.size());
  EXPECT_TRUE(samePoints(sa.scan.points, sb.scan.points));
  s.header.seed += 1;
  const Simulation c(s);
  EXPECT_FALSE(samePoints(sa.scan.points, c.sweep(120).scan.points));
}
