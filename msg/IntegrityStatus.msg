# Integrity of one output epoch of a solution: protection levels against alert limits.
Header header
string solution                      # the solution the levels bound
bool available                       # false: no usable covariance, the levels are meaningless
string reason                        # ok | no_solution | position_covariance_<problem> | ...
float64 horizontal_protection_level    # [m] HPL
float64 vertical_protection_level      # [m] VPL
float64 lateral_protection_level       # [m] across the heading (0: not computed)
float64 longitudinal_protection_level  # [m] along the heading (0: not computed)
float64 horizontal_alert_limit       # [m] HAL
float64 vertical_alert_limit         # [m] VAL
float64 lateral_alert_limit          # [m]
float64 longitudinal_alert_limit     # [m]
bool horizontal_alert                # HPL > HAL (or unavailable)
bool vertical_alert                  # VPL > VAL (or unavailable)
