#!/usr/bin/python3
"""@brief Top view of a simulated world: world.pcd rasterized by height, the route, segments."""
import argparse
import csv
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SEGMENT_COLOURS = {
    "open_sky": "tab:green",
    "canyon": "tab:red",
    "tunnel": "black",
    "feature_poor": "tab:orange",
    "intersection_dynamic": "tab:purple",
}
DEFAULT_ORIGIN_DEG = (22.99665, 120.21990)  # ScenarioHeader defaults (NCKU, Tainan)
WGS84_A_M = 6378137.0
WGS84_E2 = 6.69437999014e-3


def read_pcd_xyz(path):
    """x y z of an ascii or binary PCD (float32 fields) as an (N, 3) array."""
    with open(path, "rb") as f:
        header = {}
        while True:
            line = f.readline().decode("ascii", "replace").strip()
            if not line:
                raise ValueError(f"{path}: truncated PCD header")
            key, _, value = line.partition(" ")
            header[key.upper()] = value.split()
            if key.upper() == "DATA":
                break
        fields = header["FIELDS"]
        sizes = [int(s) for s in header["SIZE"]]
        count = int(header["POINTS"][0])
        if header["DATA"][0] == "ascii":
            data = np.loadtxt(f, ndmin=2)
            return data[:, [fields.index(k) for k in ("x", "y", "z")]]
        if header["DATA"][0] != "binary":
            raise ValueError(f"{path}: unsupported PCD data {header['DATA'][0]}")
        dtype = np.dtype([(name, "<f4" if size == 4 else f"V{size}")
                          for name, size in zip(fields, sizes)])
        cloud = np.frombuffer(f.read(count * dtype.itemsize), dtype=dtype, count=count)
        return np.stack([cloud["x"], cloud["y"], cloud["z"]], axis=1).astype(np.float64)


def geodetic_to_enu(lat_deg, lon_deg, lat0_deg, lon0_deg):
    """Small-area east/north [m] of geodetic points about (lat0, lon0) (WGS84 radii)."""
    lat0 = np.radians(lat0_deg)
    s = np.sin(lat0)
    meridian_m = WGS84_A_M * (1 - WGS84_E2) / (1 - WGS84_E2 * s * s) ** 1.5
    normal_m = WGS84_A_M / np.sqrt(1 - WGS84_E2 * s * s)
    east = np.radians(lon_deg - lon0_deg) * normal_m * np.cos(lat0)
    north = np.radians(lat_deg - lat0_deg) * meridian_m
    return east, north


def scenario_origin(path):
    """The datum of a scenario file (the simulator's defaults when it sets none)."""
    origin = list(DEFAULT_ORIGIN_DEG)
    if path:
        import yaml
        root = yaml.safe_load(open(path)) or {}
        origin = [root.get("origin_latitude_deg", origin[0]),
                  root.get("origin_longitude_deg", origin[1])]
    return origin


def top_view_raster(points, cell_m):
    """Highest point per cell_m x cell_m column (NaN where the world has no points)."""
    lo = points[:, :2].min(axis=0)
    index = np.floor((points[:, :2] - lo) / cell_m).astype(int)
    shape = index.max(axis=0) + 1
    flat = index[:, 1] * shape[0] + index[:, 0]
    top = np.full(shape[0] * shape[1], -np.inf)
    np.maximum.at(top, flat, points[:, 2])
    top[np.isinf(top)] = np.nan
    hi = lo + shape * cell_m
    return top.reshape(shape[1], shape[0]), (lo[0], hi[0], lo[1], hi[1])


def read_reference(path):
    rows = [r for r in csv.reader(open(path)) if r and not r[0].startswith("#")]
    rows = [r for r in rows if r[0].replace(".", "", 1).replace("-", "", 1).isdigit()]
    data = np.array([[float(v) for v in r[:4]] for r in rows])
    return data[:, 0], data[:, 1], data[:, 2]


def read_segments(path):
    with open(path) as f:
        return [(float(r["start_s"]), float(r["end_s"]), r["label"]) for r in csv.DictReader(f)]


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--dir", required=True, help="output folder of `ins_ndt_fdie sim`")
    parser.add_argument("--scenario", help="scenario YAML (its origin_*_deg keys, if any)")
    parser.add_argument("--origin", nargs=2, type=float, metavar=("LAT", "LON"),
                        help="ENU origin of world.pcd (default: the scenario's datum)")
    parser.add_argument("--cell", type=float, default=1.0, help="raster cell [m]")
    parser.add_argument("--out", help="PNG path (default DIR/world_top_view.png)")
    args = parser.parse_args()
    origin = args.origin or scenario_origin(args.scenario)
    points = read_pcd_xyz(os.path.join(args.dir, "world.pcd"))
    t, lat, lon = read_reference(os.path.join(args.dir, "reference.csv"))
    east, north = geodetic_to_enu(lat, lon, origin[0], origin[1])
    segments = read_segments(os.path.join(args.dir, "segments.csv"))

    fig, ax = plt.subplots(figsize=(11, 9), dpi=130)
    image, extent = top_view_raster(points, args.cell)
    colours = plt.get_cmap("viridis").copy()
    colours.set_bad("0.85")
    shown = ax.imshow(image, origin="lower", extent=extent, cmap=colours, interpolation="nearest",
                      vmin=np.nanpercentile(image, 1), vmax=np.nanpercentile(image, 99.5))
    fig.colorbar(shown, ax=ax, shrink=0.8, label="highest surface [m] (ENU up; grey: none)")
    ax.plot(east, north, color="white", lw=5.0, zorder=3)
    drawn = set()
    for start, end, label in segments:
        mask = (t >= start) & (t <= end)
        ax.plot(east[mask], north[mask], color=SEGMENT_COLOURS.get(label, "tab:gray"), lw=3.0,
                zorder=4, label=None if label in drawn else label, solid_capstyle="butt")
        drawn.add(label)
    ax.plot(east[0], north[0], "o", color="white", mec="black", ms=9, zorder=5, label="start")
    ax.set_aspect("equal")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.set_title(f"{os.path.basename(os.path.abspath(args.dir))}: world top view, route and "
                 "segments")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.07), ncol=6, framealpha=0.9)
    ax.grid(alpha=0.3)
    out = args.out or os.path.join(args.dir, "world_top_view.png")
    fig.tight_layout()
    fig.savefig(out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
