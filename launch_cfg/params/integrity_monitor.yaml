# IntegrityMonitor: protection levels of the primary solution by solution separation over
# sub-filters that each exclude one measurement class, checked against alert limits. These are
# the defaults of plugins/integrity_monitor/integrity_monitor_params.h (a test keeps them equal).
solution_name: ins_gnss_lidar          # the primary solution the levels bound
lidar_excluded_solution: ins_gnss_fi   # sub-filter without LiDAR ('' = none)
gnss_excluded_solution: ''             # sub-filter without GNSS ('' = none)
alert_limits: local_street             # Reid et al. 2019: local_street | freeway
integrity_risk_per_epoch: 1.0e-7       # per axis: error above the PL without an alert
continuity_risk_per_epoch: 1.0e-5      # per axis: false alerts of the separation tests
lidar_fault_prior: 0.001               # per epoch: a fault the LiDAR aiding hides in the primary
gnss_fault_prior: 0.001                # per epoch: a GNSS fault the filter's gate missed
max_time_offset_s: 0.02                # [s] sub-filter epochs farther from the primary's: missing
consistency_inflation: true            # sigmas x the overbound factor of the recent separations
consistency_window_s: 120              # [s] separations the factor is fitted to
consistency_sample_interval_s: 1       # [s] one separation taken per this
consistency_min_samples: 20            # fewer: the epoch is unavailable (no level claimed)
gnss_lockout_source: ins_gnss_lidar    # alert while this filter has its GNSS locked out ('': never)
write_csv: true                        # integrity_<solution_name>.csv in the run's output folder
csv_file_name: ''                      # '': integrity_<solution_name>.csv
