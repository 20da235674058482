/** @brief GNSS sky model: satellite visibility, NLOS and DOP by ray casting from the antenna. */
#pragma once

#include "gnss_faults.h"
#include "ray_caster.h"

#include <ins_ndt_fdie/config.h>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace ins_ndt_fdie::sim {

/**
 * The scenario's `gnss` section: receiver rate and mounting, the fixed sky, open-sky DGNSS
 * noise (the gnss_generator's white noise + Gauss-Markov multipath) and the environment terms.
 */
struct GnssSimParams {
  double rate_hz = 10.0;                                            ///< fixes per second
  std::vector<double> lever_arm_body_to_gnss_m = {-0.2, 0.0, 1.5};  ///< [m] antenna in body FLU
  std::string status = "dgnss";                                     ///< reported fix type
  int satellite_count = 20;                                         ///< directions of the fixed sky
  double elevation_mask_deg = 10.0;                                 ///< [deg] lowest satellite
  double sky_ray_max_range_m = 400.0;                               ///< [m] rays toward satellites
  double open_sky_sigma_horizontal_m = 0.3;                         ///< [m] DGNSS white noise
  double open_sky_sigma_vertical_m = 0.6;                           ///< [m]
  double multipath_sigma_horizontal_m = 0.2;  ///< [m] Gauss-Markov steady state
  double multipath_sigma_vertical_m = 0.4;    ///< [m]
  double multipath_time_constant_s = 20.0;    ///< [s]
  double max_dop_ratio = 30.0;                ///< cap of DOP / open-sky DOP (near-singular skies)
  double reflector_max_distance_m = 30.0;     ///< [m] farthest facade that can reflect a signal
  double nlos_min_jump_m = 5.0;   ///< [m] a reflection bias this large makes an NLOS epoch
  double nlos_max_jump_m = 40.0;  ///< [m] reflection biases are limited to this magnitude
  double reported_sigma_horizontal_m = 0.4;  ///< [m] open sky; scaled by DOP, NLOS ignored
  double reported_sigma_vertical_m = 0.8;    ///< [m]
  double velocity_sigma_mps = 0.05;          ///< [m/s] open-sky Doppler velocity noise
  double reported_velocity_sigma_mps = 0.1;  ///< [m/s]
  /** A recorded real error series (CSV time_s,east_m,north_m,up_m: the errors_gnss_only.csv of
   *  `ins_ndt_fdie run` on a real recording; relative to the scenario file) replayed instead
   *  of the sky model's error on the segments labelled replay_on_segment; "" = off. */
  std::string replay_error_series_csv;
  std::string replay_on_segment = "canyon";  ///< segment label, or "all"
  double replay_time_offset_s = 0.0;         ///< [s] series time at scenario time 0
  /** Injected faults on the receiver output (the `faults` list; empty: none). */
  std::vector<GnssFaultParams> faults;
  template <class V>
  void visit(V& v) {
    v.number("rate_hz", rate_hz, 1.0, 20.0);
    v.vector("lever_arm_body_to_gnss_m", lever_arm_body_to_gnss_m, 3);
    v.choice("status", status, {"single", "sbas", "dgnss"});
    v.integer("satellite_count", satellite_count, 4, 64);
    v.number("elevation_mask_deg", elevation_mask_deg, 0.0, 45.0);
    v.number("sky_ray_max_range_m", sky_ray_max_range_m, 50.0, 5000.0);
    v.number("open_sky_sigma_horizontal_m", open_sky_sigma_horizontal_m, 0.0, 20.0);
    v.number("open_sky_sigma_vertical_m", open_sky_sigma_vertical_m, 0.0, 40.0);
    v.number("multipath_sigma_horizontal_m", multipath_sigma_horizontal_m, 0.0, 20.0);
    v.number("multipath_sigma_vertical_m", multipath_sigma_vertical_m, 0.0, 40.0);
    v.number("multipath_time_constant_s", multipath_time_constant_s, 0.1, 3600.0);
    v.number("max_dop_ratio", max_dop_ratio, 1.0, 1000.0);
    v.number("reflector_max_distance_m", reflector_max_distance_m, 1.0, 500.0);
    v.number("nlos_min_jump_m", nlos_min_jump_m, 0.0, 100.0);
    v.number("nlos_max_jump_m", nlos_max_jump_m, 0.0, 500.0);
    v.number("reported_sigma_horizontal_m", reported_sigma_horizontal_m, 0.01, 50.0);
    v.number("reported_sigma_vertical_m", reported_sigma_vertical_m, 0.01, 100.0);
    v.number("velocity_sigma_mps", velocity_sigma_mps, 0.0, 5.0);
    v.number("reported_velocity_sigma_mps", reported_velocity_sigma_mps, 0.001, 5.0);
    v.text("replay_error_series_csv", replay_error_series_csv);
    v.choice("replay_on_segment", replay_on_segment,
             {"canyon", "open_sky", "tunnel", "feature_poor", "intersection_dynamic", "all"});
    v.number("replay_time_offset_s", replay_time_offset_s, 0.0, 1e6);
  }
};

/** Strict load of the gnss section (ConfigError naming the key), its `faults` list included;
 *  checks min <= max jump. */
GnssSimParams loadGnssSimParams(const mrpt::containers::yaml& section, const std::string& context);

/** Unit vector from the receiver toward a satellite (ENU), fixed over a drive. */
struct SatelliteDirection {
  double azimuth_deg = 0.0;    ///< clockwise from north
  double elevation_deg = 0.0;  ///< above the horizon
  Eigen::Vector3d unitEnu() const;
};

/**
 * A deterministic sky: azimuths stratified over 360 deg (one satellite per sector, jittered),
 * elevations with sin(el) uniform above the mask, as a real constellation's distribution.
 */
std::vector<SatelliteDirection> makeSky(int count, double elevation_mask_deg, uint64_t seed);

/** What a receiver at one place sees of the sky. */
struct SkyObservation {
  int visible = 0;       ///< line of sight
  int nlos = 0;          ///< blocked, but received by a facade reflection (tracked, biased)
  int blocked = 0;       ///< neither: not tracked
  bool has_fix = false;  ///< >= 4 tracked satellites (visible + nlos) with a solvable geometry
  double hdop = 0.0, vdop = 0.0;  ///< of the tracked satellites (0 without a fix)
  /** Least-squares position bias of the NLOS extra path lengths (before clamping) [m]. */
  Eigen::Vector3d nlos_bias_enu_m = Eigen::Vector3d::Zero();
};

/**
 * Casts a ray from the antenna toward every satellite through the static world. A blocked
 * satellite is NLOS when a facade (near-vertical surface) lies within reflector_max_distance_m
 * on the mirrored azimuth at the same elevation, and the satellite is in view from that
 * reflection point; its extra path is 2 d cos^2(el). The receiver's elevation-weighted
 * (sin^2 el) least-squares solution over the tracked satellites (position + clock) turns
 * those extra paths into a position bias; DOPs are of the same weighted geometry.
 */
SkyObservation observeSky(const RayCaster& caster, const Eigen::Vector3d& antenna_enu_m,
                          const std::vector<SatelliteDirection>& sky, const GnssSimParams& params);

/** Elevation-weighted HDOP and VDOP of line-of-sight unit vectors (false: < 4 or singular). */
bool dilutionOfPrecision(const std::vector<Eigen::Vector3d>& unit_enu, double& hdop, double& vdop);

/** The reflection bias limited to nlos_max_jump_m in magnitude (direction kept). */
Eigen::Vector3d limitNlosBias(const Eigen::Vector3d& bias_enu_m, const GnssSimParams& params);

}  // namespace ins_ndt_fdie::sim
