/** @brief Conversion of route truth to the generators' TrajectorySample. */
#include "route_trajectory.h"

namespace ins_ndt_fdie::sim {

TrajectorySample toTrajectorySample(const VehicleState& state, double time_offset_s) {
  TrajectorySample s;
  s.t = state.t + time_offset_s;
  s.position_enu_m = state.position_enu_m;
  s.velocity_enu_mps = state.velocity_enu_mps;
  s.acceleration_enu_mps2 = state.acceleration_enu_mps2;
  s.q_enu_from_flu = state.attitude;
  s.angular_rate_flu_radps = state.angular_rate_body_radps;
  return s;
}

}  // namespace ins_ndt_fdie::sim
