# FdieArbitrator: per scan, the FDE's choice between the INS/GNSS state and the NDT pose
# (paper 2.4.2), with protection levels. These are the defaults of
# plugins/fdie_arbitrator/fdie_arbitrator.h and odometry_fde.h (a test keeps them equal).
solution_name: ndt_fde
nav_state_source: ''          # NavStateEvent source to follow ('' = any)
scan_match_source: ''         # ScanMatchEvent source to follow ('' = any)
state_buffer_s: 5.0           # [s] NavStates kept to find the one at a scan's time
write_decisions_csv: true     # fdie_decisions_<solution>.csv in the run's output folder
fde:
  false_alarm_probability: 0.001  # size of the 6-DoF chi-square test (threshold 22.458)
  min_nvtl: 0.7                   # NDT results below: unhealthy, excluded
  max_time_offset_s: 0.05         # [s] NDT and INS epochs farther apart: not compared
  ndt_position_std_floor_m: 0.0   # [m] added in quadrature to the NDT position std
  ndt_attitude_std_floor_deg: 0.0 # [deg] added in quadrature to the NDT attitude std
  choose: smaller_horizontal_variance  # of two consistent solutions (ndt_when_consistent, fused)
  ndt_covariance: absolute        # what ScanMatch::covariance describes (relative_to_prior)
  ins_position_std_scale: 1.0     # INS/GNSS position std multiplier in the test and the choice
  horizontal_k: 6.0               # HPL = k sigma_major (SBAS K_H)
  vertical_k: 5.33                # VPL = k sigma_up (SBAS K_V)
  horizontal_alert_limit_m: 0.72  # [m]
  vertical_alert_limit_m: 1.47    # [m]
