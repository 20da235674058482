/** @brief IMU grade presets in datasheet units and their conversion to SI. */
#include <ins_ndt_fdie/imu_grades.h>

namespace ins_ndt_fdie::ins {

ImuGrade tacticalGradePwrPak7() {
  ImuGrade grade;
  grade.name = "tactical";
  grade.accel_bias_instability_mg = 0.012;
  grade.gyro_bias_instability_degph = 0.8;
  grade.accel_random_walk_mps_per_sqrt_h = 0.025;
  grade.gyro_random_walk_deg_per_sqrt_h = 0.06;
  grade.accel_bias_correlation_time_s = 3600.0;
  grade.gyro_bias_correlation_time_s = 3600.0;
  grade.accel_turn_on_bias_mg = 0.5;
  grade.gyro_turn_on_bias_degph = 10.0;
  grade.accel_scale_factor_ppm = 300.0;
  grade.gyro_scale_factor_ppm = 300.0;
  grade.scale_factor_correlation_time_s = 3600.0;
  return grade;
}

ImuGrade consumerGradeMems() {
  ImuGrade grade;
  grade.name = "consumer";
  grade.accel_bias_instability_mg = 0.05;
  grade.gyro_bias_instability_degph = 10.0;
  grade.accel_random_walk_mps_per_sqrt_h = 0.1;
  grade.gyro_random_walk_deg_per_sqrt_h = 0.3;
  grade.accel_bias_correlation_time_s = 300.0;
  grade.gyro_bias_correlation_time_s = 300.0;
  grade.accel_turn_on_bias_mg = 20.0;
  grade.gyro_turn_on_bias_degph = 3600.0;
  grade.accel_scale_factor_ppm = 5000.0;
  grade.gyro_scale_factor_ppm = 5000.0;
  grade.scale_factor_correlation_time_s = 3600.0;
  return grade;
}

ImuErrorSigmasSi toSi(const ImuGrade& grade) {
  ImuErrorSigmasSi si;
  si.accel_bias_instability_mps2 = milliGToMps2(grade.accel_bias_instability_mg);
  si.gyro_bias_instability_radps = degPerHourToRadPerSec(grade.gyro_bias_instability_degph);
  si.accel_noise_density_mps2_per_sqrt_hz =
      mpsPerSqrtHourToMps2PerSqrtHz(grade.accel_random_walk_mps_per_sqrt_h);
  si.gyro_noise_density_radps_per_sqrt_hz =
      degPerSqrtHourToRadpsPerSqrtHz(grade.gyro_random_walk_deg_per_sqrt_h);
  si.accel_bias_correlation_time_s = grade.accel_bias_correlation_time_s;
  si.gyro_bias_correlation_time_s = grade.gyro_bias_correlation_time_s;
  si.accel_turn_on_bias_mps2 = milliGToMps2(grade.accel_turn_on_bias_mg);
  si.gyro_turn_on_bias_radps = degPerHourToRadPerSec(grade.gyro_turn_on_bias_degph);
  si.accel_scale_factor = ppmToFraction(grade.accel_scale_factor_ppm);
  si.gyro_scale_factor = ppmToFraction(grade.gyro_scale_factor_ppm);
  si.scale_factor_correlation_time_s = grade.scale_factor_correlation_time_s;
  return si;
}

bool imuGradeByName(const std::string& name, ImuGrade& grade) {
  if (name == "tactical") {
    grade = tacticalGradePwrPak7();
    return true;
  }
  if (name == "consumer") {
    grade = consumerGradeMems();
    return true;
  }
  return false;
}

}  // namespace ins_ndt_fdie::ins
