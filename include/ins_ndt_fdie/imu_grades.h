/** @brief IMU error presets (tactical = paper Table 2 PwrPak7, consumer = phone MEMS) and units. */
#pragma once

#include <cmath>
#include <string>

namespace ins_ndt_fdie::ins {

constexpr double kStandardGravity_mps2 = 9.80665;
constexpr double kDegreesToRadians = 3.14159265358979323846 / 180.0;

// Unit conversions; each name says from what to what.
constexpr double milliGToMps2(double value_mg) { return value_mg * 1e-3 * kStandardGravity_mps2; }
constexpr double degPerHourToRadPerSec(double value_degph) {
  return value_degph * kDegreesToRadians / 3600.0;
}
constexpr double degPerSecToRadPerSec(double value_degps) {
  return value_degps * kDegreesToRadians;
}
/** Velocity random walk m/s/sqrt(h) -> white accel noise density m/s²/sqrt(Hz) (= m/s/sqrt(s)). */
constexpr double mpsPerSqrtHourToMps2PerSqrtHz(double value) { return value / 60.0; }
/** Angle random walk deg/sqrt(h) -> white gyro noise density rad/s/sqrt(Hz) (= rad/sqrt(s)). */
constexpr double degPerSqrtHourToRadpsPerSqrtHz(double value) {
  return value * kDegreesToRadians / 60.0;
}
constexpr double ppmToFraction(double value_ppm) { return value_ppm * 1e-6; }

/**
 * An IMU grade in datasheet units. The bias-instability figures are used as the steady-state
 * sigma of a first-order Gauss-Markov process with the given correlation time (common
 * practice; an Allan floor B corresponds to a GM sigma of about B / 0.664). Turn-on bias and
 * scale factor sigmas are the initial uncertainties of the filter states and the spread from
 * which the simulator draws its constant errors.
 */
struct ImuGrade {
  std::string name;
  double accel_bias_instability_mg = 0.0;
  double gyro_bias_instability_degph = 0.0;
  double accel_random_walk_mps_per_sqrt_h = 0.0;  ///< velocity random walk
  double gyro_random_walk_deg_per_sqrt_h = 0.0;   ///< angle random walk
  double accel_bias_correlation_time_s = 3600.0;
  double gyro_bias_correlation_time_s = 3600.0;
  double accel_turn_on_bias_mg = 0.0;
  double gyro_turn_on_bias_degph = 0.0;
  double accel_scale_factor_ppm = 0.0;
  double gyro_scale_factor_ppm = 0.0;
  double scale_factor_correlation_time_s = 3600.0;

  /** The figures as parameters (a scenario's `imu.errors`); the name is not one of them. */
  template <class V>
  void visit(V& v) {
    v.number("accel_bias_instability_mg", accel_bias_instability_mg, 0.0, 100.0);
    v.number("gyro_bias_instability_degph", gyro_bias_instability_degph, 0.0, 1000.0);
    v.number("accel_random_walk_mps_per_sqrt_h", accel_random_walk_mps_per_sqrt_h, 0.0, 10.0);
    v.number("gyro_random_walk_deg_per_sqrt_h", gyro_random_walk_deg_per_sqrt_h, 0.0, 100.0);
    v.number("accel_bias_correlation_time_s", accel_bias_correlation_time_s, 1.0, 1e6);
    v.number("gyro_bias_correlation_time_s", gyro_bias_correlation_time_s, 1.0, 1e6);
    v.number("accel_turn_on_bias_mg", accel_turn_on_bias_mg, 0.0, 1000.0);
    v.number("gyro_turn_on_bias_degph", gyro_turn_on_bias_degph, 0.0, 36000.0);
    v.number("accel_scale_factor_ppm", accel_scale_factor_ppm, 0.0, 1e5);
    v.number("gyro_scale_factor_ppm", gyro_scale_factor_ppm, 0.0, 1e5);
    v.number("scale_factor_correlation_time_s", scale_factor_correlation_time_s, 1.0, 1e6);
  }
};

/**
 * Tactical grade: NovAtel PwrPak7 as given by the paper's Table 2 (bias instability 0.012 mg,
 * 0.8 deg/h; random walk 0.025 m/s/sqrt(h), 0.06 deg/sqrt(h)). Not in the table, assumed:
 * correlation times 1 h, residual turn-on biases 0.5 mg / 10 deg/h, scale factors 300 ppm.
 */
ImuGrade tacticalGradePwrPak7();

/**
 * Consumer grade: a phone / automotive MEMS IMU (typical BMI160 / ICM-20xxx class figures:
 * 180 ug/sqrt(Hz) ~ 0.1 m/s/sqrt(h), 0.005 deg/s/sqrt(Hz) ~ 0.3 deg/sqrt(h), bias instability
 * 0.05 mg and 10 deg/h with 300 s correlation, turn-on 20 mg and 1 deg/s, scale 5000 ppm).
 */
ImuGrade consumerGradeMems();

/** The same figures in SI units, as the filter and the simulator use them. */
struct ImuErrorSigmasSi {
  double accel_bias_instability_mps2 = 0.0;
  double gyro_bias_instability_radps = 0.0;
  double accel_noise_density_mps2_per_sqrt_hz = 0.0;
  double gyro_noise_density_radps_per_sqrt_hz = 0.0;
  double accel_bias_correlation_time_s = 3600.0;
  double gyro_bias_correlation_time_s = 3600.0;
  double accel_turn_on_bias_mps2 = 0.0;
  double gyro_turn_on_bias_radps = 0.0;
  double accel_scale_factor = 0.0;  ///< fraction (1e-6 = 1 ppm)
  double gyro_scale_factor = 0.0;
  double scale_factor_correlation_time_s = 3600.0;
};

ImuErrorSigmasSi toSi(const ImuGrade& grade);

/** "tactical" or "consumer"; returns false for any other name. */
bool imuGradeByName(const std::string& name, ImuGrade& grade);

}  // namespace ins_ndt_fdie::ins
