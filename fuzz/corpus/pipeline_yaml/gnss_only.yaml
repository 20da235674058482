# GNSS-only baseline: every accepted fix, converted to the local ENU datum.
# ins_ndt_fdie run --pipeline launch_cfg/pipelines/gnss_only.yaml --bag B.bag --reference R.csv --out DIR
name: gnss_only
datum: {source: first_fix}
solutions: {primary: gnss_only}
inputs:
  topics: {gnss_fix: /gnss/fix, gnss_velocity: /gnss/vel}
  required: [gnss_fix]
  reorder_window_s: 0.5
plugins:
  - module: libins_ndt_fdie_gnss_only.so
    class_name: ins_ndt_fdie::GnssOnly
    name: gnss_only
    params: {file: ../params/gnss_only.yaml}
