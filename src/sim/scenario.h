/** @brief Simulator scenario description (world, route, vehicle, LiDAR) and strict YAML loading. */
#pragma once

#include <ins_ndt_fdie/config.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ins_ndt_fdie::sim {

/** Segment labels of the route, also the environment style of the blocks beside a leg. */
const std::vector<std::string>& segmentLabels();

/** One straight street leg of the route, from the previous vertex to `to_m`. */
struct LegParams {
  std::vector<double> to_m = {0.0, 0.0};  ///< [m] ENU east, north of the leg's end vertex
  std::string type = "open_sky";          ///< one of segmentLabels()
  double max_speed_mps = 15.0;            ///< [m/s] speed limit on this leg
  template <class V>
  void visit(V& v) {
    v.vector("to_m", to_m, 2);
    v.choice("type", type, segmentLabels());
    v.number("max_speed_mps", max_speed_mps, 0.5, 40.0);
  }
};

struct RouteParams {
  std::vector<double> start_m = {0.0, 0.0};  ///< [m] ENU start vertex (mid-street for loops)
  bool closed = true;                   ///< last leg returns to start_m, collinear with the first
  int laps = 1;                         ///< times the closed loop is driven
  double turn_radius_m = 12.0;          ///< [m] radius of the circular part of each turn
  double turn_transition_m = 14.0;      ///< [m] curvature ramp (clothoid-like) length per side
  double max_lateral_accel_mps2 = 2.0;  ///< [m/s^2] sets the speed through turns
  double max_longitudinal_accel_mps2 = 1.2;  ///< [m/s^2] peak of the smooth speed transitions
  double max_jerk_mps3 = 1.0;                ///< [m/s^3] peak rate of change of the acceleration
  double initial_static_s = 10.0;            ///< [s] standing still before moving (INS alignment)
  double final_static_s = 5.0;               ///< [s] standing still at the end
  double stop_duration_s = 6.0;              ///< [s] wait at each intersection_dynamic intersection
  double stop_before_intersection_m = 12.0;  ///< [m] stop line before the intersection centre
  std::vector<LegParams> legs;               ///< parsed from the `legs` list
  template <class V>
  void visit(V& v) {
    v.vector("start_m", start_m, 2);
    v.boolean("closed", closed);
    v.integer("laps", laps, 1, 100);
    v.number("turn_radius_m", turn_radius_m, 3.0, 500.0);
    v.number("turn_transition_m", turn_transition_m, 0.0, 100.0);
    v.number("max_lateral_accel_mps2", max_lateral_accel_mps2, 0.2, 8.0);
    v.number("max_longitudinal_accel_mps2", max_longitudinal_accel_mps2, 0.1, 5.0);
    v.number("max_jerk_mps3", max_jerk_mps3, 0.1, 20.0);
    v.number("initial_static_s", initial_static_s, 0.0, 600.0);
    v.number("final_static_s", final_static_s, 0.0, 600.0);
    v.number("stop_duration_s", stop_duration_s, 0.0, 300.0);
    v.number("stop_before_intersection_m", stop_before_intersection_m, 0.0, 100.0);
  }
};

/** A smooth ground step (quintic smoothstep) along one axis: a gentle slope of the terrain. */
struct GroundRampParams {
  std::string axis = "x";  ///< the ENU axis the height changes along
  double at_m = 0.0;       ///< [m] centre of the ramp along `axis`
  double rise_m = 3.0;     ///< [m] height gained across the ramp (negative: descent)
  double length_m = 80.0;  ///< [m] ramp length (max grade = 1.875 rise/length)
  template <class V>
  void visit(V& v) {
    v.choice("axis", axis, {"x", "y"});
    v.number("at_m", at_m, -1e5, 1e5);
    v.number("rise_m", rise_m, -50.0, 50.0);
    v.number("length_m", length_m, 5.0, 5000.0);
  }
};

/** An explicit box of the world (walls, test targets). */
struct ExtraBoxParams {
  std::vector<double> center_m = {0.0, 0.0, 0.0};  ///< [m] ENU centre
  std::vector<double> size_m = {1.0, 1.0, 1.0};    ///< [m] length (local x), width, height
  double yaw_deg = 0.0;                            ///< [deg] about up, from east
  double reflectivity = 0.5;                       ///< [0, 1]
  template <class V>
  void visit(V& v) {
    v.vector("center_m", center_m, 3);
    v.vector("size_m", size_m, 3);
    v.number("yaw_deg", yaw_deg, -360.0, 360.0);
    v.number("reflectivity", reflectivity, 0.0, 1.0);
  }
};

struct WorldParams {
  bool procedural_blocks = true;  ///< false: only the ground, the trench and extra_boxes
  std::vector<double> grid_origin_m = {0.0, 0.0};  ///< [m] ENU of street intersection (0, 0)
  int streets_x = 6;             ///< north-south streets at x = origin + i * block_pitch_m
  int streets_y = 4;             ///< east-west streets at y = origin + j * block_pitch_m
  double block_pitch_m = 110.0;  ///< [m] distance between street centre lines
  double street_width_m = 16.0;  ///< [m] kerb to kerb
  double sidewalk_m = 3.0;       ///< [m] kerb to building line
  double canyon_height_min_m = 35.0, canyon_height_max_m = 80.0;  ///< [m]
  double city_height_min_m = 10.0, city_height_max_m = 30.0;      ///< [m]
  double low_height_min_m = 4.0, low_height_max_m = 9.0;          ///< [m] open_sky buildings
  double tunnel_clearance_m = 5.0;    ///< [m] ceiling height above the road
  double trench_x_m = 0.0;            ///< [m] centre of a north-south ravine (0 with width 0: none)
  double trench_width_m = 0.0;        ///< [m] ravine width; east-west streets cross on bridges
  double trench_depth_m = 6.0;        ///< [m]
  int vehicles_per_intersection = 2;  ///< cross traffic at intersection_dynamic nodes
  int pedestrians_per_intersection = 3;        ///< walking on the crosswalks
  double cross_traffic_speed_mps = 9.0;        ///< [m/s]
  double pedestrian_speed_mps = 1.3;           ///< [m/s]
  std::vector<GroundRampParams> ground_ramps;  ///< parsed from the `ground_ramps` list
  std::vector<ExtraBoxParams> extra_boxes;     ///< parsed from the `extra_boxes` list
  template <class V>
  void visit(V& v) {
    v.boolean("procedural_blocks", procedural_blocks);
    v.vector("grid_origin_m", grid_origin_m, 2);
    v.integer("streets_x", streets_x, 2, 200);
    v.integer("streets_y", streets_y, 2, 200);
    v.number("block_pitch_m", block_pitch_m, 30.0, 1000.0);
    v.number("street_width_m", street_width_m, 4.0, 80.0);
    v.number("sidewalk_m", sidewalk_m, 0.0, 20.0);
    v.number("canyon_height_min_m", canyon_height_min_m, 3.0, 500.0);
    v.number("canyon_height_max_m", canyon_height_max_m, 3.0, 500.0);
    v.number("city_height_min_m", city_height_min_m, 3.0, 500.0);
    v.number("city_height_max_m", city_height_max_m, 3.0, 500.0);
    v.number("low_height_min_m", low_height_min_m, 2.0, 100.0);
    v.number("low_height_max_m", low_height_max_m, 2.0, 100.0);
    v.number("tunnel_clearance_m", tunnel_clearance_m, 3.0, 20.0);
    v.number("trench_x_m", trench_x_m, -1e5, 1e5);
    v.number("trench_width_m", trench_width_m, 0.0, 200.0);
    v.number("trench_depth_m", trench_depth_m, 0.5, 50.0);
    v.integer("vehicles_per_intersection", vehicles_per_intersection, 0, 20);
    v.integer("pedestrians_per_intersection", pedestrians_per_intersection, 0, 40);
    v.number("cross_traffic_speed_mps", cross_traffic_speed_mps, 0.5, 30.0);
    v.number("pedestrian_speed_mps", pedestrian_speed_mps, 0.2, 4.0);
  }
};

/** Body motion beyond the road: ride height, suspension roll/pitch and vibration. */
struct VehicleParams {
  double body_height_above_road_m = 0.6;          ///< [m] body (IMU) origin above the road surface
  double roll_per_lateral_accel_deg = 0.5;        ///< [deg per m/s^2] body roll outward in turns
  double pitch_per_longitudinal_accel_deg = 0.4;  ///< [deg per m/s^2] nose dips when braking
  double vibration_amplitude_deg = 0.08;          ///< [deg] at 15 m/s, scales with speed
  double vibration_frequency_hz = 1.6;            ///< [Hz] body bounce mode
  template <class V>
  void visit(V& v) {
    v.number("body_height_above_road_m", body_height_above_road_m, 0.0, 5.0);
    v.number("roll_per_lateral_accel_deg", roll_per_lateral_accel_deg, 0.0, 5.0);
    v.number("pitch_per_longitudinal_accel_deg", pitch_per_longitudinal_accel_deg, 0.0, 5.0);
    v.number("vibration_amplitude_deg", vibration_amplitude_deg, 0.0, 2.0);
    v.number("vibration_frequency_hz", vibration_frequency_hz, 0.1, 20.0);
  }
};

struct LidarParams {
  double rate_hz = 10.0;              ///< sweeps per second
  double azimuth_step_deg = 0.2;      ///< [deg] between firings
  double max_range_m = 100.0;         ///< [m] no return beyond
  double min_range_m = 1.0;           ///< [m] returns closer are dropped (own vehicle)
  double range_noise_std_m = 0.02;    ///< [m] Gaussian range noise
  double dropout_probability = 0.01;  ///< random no-return rate per ray
  /** [m] Detection limit of a 10 %-reflectivity Lambertian target hit head-on. The echo power
   *  falls as reflectivity x cos(incidence) / range^2, so a target of reflectivity rho seen at
   *  incidence theta returns up to this x sqrt(rho cos(theta) / 0.1): dark far walls and
   *  grazing far road give no echo, as on a real VLP-16. 0 disables the model. */
  double range_at_10pct_reflectivity_m = 80.0;
  double intensity_noise_std = 2.0;        ///< on the 0..255 scale
  double sweep_start_azimuth_deg = 180.0;  ///< [deg] clockwise from forward (180 = behind)
  std::vector<double> lever_arm_body_to_lidar_m = {0.3, 0.0, 1.3};     ///< [m] in body FLU
  std::vector<double> boresight_body_to_lidar_deg = {0.3, -0.2, 0.5};  ///< roll, pitch, yaw
  bool produce_undistorted = true;  ///< also the deskewed truth scan
  std::string frame_id = "velodyne";
  template <class V>
  void visit(V& v) {
    v.number("rate_hz", rate_hz, 5.0, 20.0);
    v.number("azimuth_step_deg", azimuth_step_deg, 0.1, 0.4);
    v.number("max_range_m", max_range_m, 5.0, 200.0);
    v.number("min_range_m", min_range_m, 0.0, 5.0);
    v.number("range_noise_std_m", range_noise_std_m, 0.0, 1.0);
    v.number("dropout_probability", dropout_probability, 0.0, 1.0);
    v.number("range_at_10pct_reflectivity_m", range_at_10pct_reflectivity_m, 0.0, 500.0);
    v.number("intensity_noise_std", intensity_noise_std, 0.0, 100.0);
    v.number("sweep_start_azimuth_deg", sweep_start_azimuth_deg, 0.0, 360.0);
    v.vector("lever_arm_body_to_lidar_m", lever_arm_body_to_lidar_m, 3);
    v.vector("boresight_body_to_lidar_deg", boresight_body_to_lidar_deg, 3);
    v.boolean("produce_undistorted", produce_undistorted);
    v.text("frame_id", frame_id);
  }
};

/** The top-level scalar keys of a scenario file. */
struct ScenarioHeader {
  std::string name = "unnamed";
  int seed = 1;             ///< every random draw of the world and sensors derives from it
  double duration_s = 0.0;  ///< [s] 0: the whole route; otherwise truncated
  /** Geodetic datum of the scenario's ENU frame (default: NCKU campus, Tainan, as the paper). */
  double origin_latitude_deg = 22.99665;
  double origin_longitude_deg = 120.21990;
  double origin_height_m = 40.0;       ///< [m] above the WGS84 ellipsoid
  double start_time_s = 1600000000.0;  ///< [s] UTC stamp of t = 0 in the bag
  template <class V>
  void visit(V& v) {
    v.text("name", name);
    v.integer("seed", seed, 0, 2000000000);
    v.number("duration_s", duration_s, 0.0, 1e6);
    v.number("origin_latitude_deg", origin_latitude_deg, -89.0, 89.0);
    v.number("origin_longitude_deg", origin_longitude_deg, -180.0, 180.0);
    v.number("origin_height_m", origin_height_m, -500.0, 9000.0);
    v.number("start_time_s", start_time_s, 0.0, 4e9);
  }
};

struct Scenario {
  ScenarioHeader header;
  WorldParams world;
  RouteParams route;
  VehicleParams vehicle;
  LidarParams lidar;
  /** Sections parsed by the IMU and GNSS generators with their own strict Params. */
  mrpt::containers::yaml imu_section = mrpt::containers::yaml::Map();
  mrpt::containers::yaml gnss_section = mrpt::containers::yaml::Map();
  std::string source;  ///< file name or context, for messages
};

/** Parses a scenario map; throws ConfigError naming `context`, the section and the key. */
Scenario parseScenario(const mrpt::containers::yaml& root, const std::string& context);
/** Reads and parses a scenario file. */
Scenario loadScenario(const std::string& path);

}  // namespace ins_ndt_fdie::sim
