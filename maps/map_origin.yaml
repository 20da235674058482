# Datum of the local ENU frame `map` (DESIGN.md section 4).
# Pipelines with `datum: {source: file, file: maps/map_origin.yaml}` use it; the default
# pipelines take the first valid GNSS fix instead.
latitude_deg: 37.721000009
longitude_deg: -122.472299089
height_m: 31.6392
