# GnssOnly: the baseline solution (each accepted fix converted to the datum).
# These are the defaults of plugins/gnss_only/gnss_only.h (a test keeps them equal).
solution_name: gnss_only
min_fix_status: single      # single | sbas | dgnss | rtk_float | rtk_fixed
max_velocity_age_s: 0.25    # [s] attach the latest GNSS velocity if at most this old
