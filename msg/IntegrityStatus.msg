# Integrity of one epoch's output solution: protection levels against alert limits.
Header header
string solution                      # ins_gnss | ins_gnss_lidar | "" (none)
bool available                       # false: no usable covariance, the levels are meaningless
string reason                        # ok | no_solution | position_covariance_<problem>
float64 horizontal_protection_level  # [m] HPL
float64 vertical_protection_level    # [m] VPL
float64 horizontal_alert_limit       # [m] HAL
float64 vertical_alert_limit         # [m] VAL
bool horizontal_alert                # HPL > HAL (or unavailable)
bool vertical_alert                  # VPL > VAL (or unavailable)
