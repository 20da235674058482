#!/usr/bin/python3
"""@brief Figures of an `ins_ndt_fdie eval` report: trajectory overlay, errors vs time, RMSE bars.

usage: plot_report.py --reference R.csv --estimate [NAME=]F.csv [...] --errors-dir DIR --out DIR
                      [--bands BANDS.csv] [--title T]

Writes trajectory.png, errors_vs_time.png and rmse.png into --out. The errors come from the
errors_<NAME>.csv files that `ins_ndt_fdie eval` (or `run`) wrote into --errors-dir. Estimates
ending in .tum hold ENU positions in the frame at the reference's first epoch, as `eval`
assumes without --datum. --bands is a CSV with a header and columns start_s,end_s,label (same
clock as the trajectories), e.g. fault or exclusion intervals, drawn as shaded spans.
Uses only Debian's numpy and matplotlib (Agg backend, no display needed).
"""

import argparse
import csv
import os
import re
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
from matplotlib.patches import Patch  # noqa: E402

WGS84_A_M = 6378137.0
WGS84_F = 1.0 / 298.257223563
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)
ERROR_COLUMNS = ("time_s", "east_m", "north_m", "up_m", "along_m", "cross_m", "horizontal_m",
                 "spatial_m")


class InputError(Exception):
    """A missing or malformed input file: reported as one line, exit code 1."""


def geodetic_to_ecef(lat_deg, lon_deg, height_m):
    lat, lon = np.radians(lat_deg), np.radians(lon_deg)
    prime_vertical_m = WGS84_A_M / np.sqrt(1.0 - WGS84_E2 * np.sin(lat) ** 2)
    return np.stack([(prime_vertical_m + height_m) * np.cos(lat) * np.cos(lon),
                     (prime_vertical_m + height_m) * np.cos(lat) * np.sin(lon),
                     (prime_vertical_m * (1.0 - WGS84_E2) + height_m) * np.sin(lat)], axis=-1)


def enu_from_geodetic(lat_deg, lon_deg, height_m, origin):
    """(N, 3) ENU [m] of the points in the tangent frame at origin = (lat, lon, height)."""
    lat, lon = np.radians(origin[0]), np.radians(origin[1])
    ecef_to_enu = np.array([
        [-np.sin(lon), np.cos(lon), 0.0],
        [-np.sin(lat) * np.cos(lon), -np.sin(lat) * np.sin(lon), np.cos(lat)],
        [np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)]])
    difference = geodetic_to_ecef(lat_deg, lon_deg, height_m) - geodetic_to_ecef(*origin)
    return difference @ ecef_to_enu.T


def load_table(path, columns, delimiter, what, header_lines=0):
    if not os.path.isfile(path):
        raise InputError(f"{what} {path}: no such file")
    try:
        table = np.loadtxt(path, comments="#", delimiter=delimiter, ndmin=2,
                           skiprows=header_lines)
    except ValueError as error:
        raise InputError(f"{what} {path}: {error}") from None
    if table.shape[0] == 0 or table.shape[1] != columns:
        raise InputError(f"{what} {path}: expected rows of {columns} columns, got shape "
                         f"{table.shape}")
    return table


def read_reference_format(path, what):
    """(time_s, lat_deg, lon_deg, height_m) of a reference-format CSV."""
    table = load_table(path, 10, ",", what)
    return table[:, 0], table[:, 1], table[:, 2], table[:, 3]


def read_trajectory_enu(path, origin, what):
    """(time_s, (N, 3) ENU [m]) of a reference-format CSV or a TUM file."""
    if path.lower().endswith(".tum"):
        table = load_table(path, 8, None, what)
        return table[:, 0], table[:, 1:4]
    time_s, lat, lon, height = read_reference_format(path, what)
    return time_s, enu_from_geodetic(lat, lon, height, origin)


def break_at_gaps(time_s, values, factor=5.0):
    """Inserts NaN rows where the time step exceeds `factor` x the median, so that plotted
    lines do not bridge outages."""
    if len(time_s) < 3:
        return time_s, values
    dt = np.diff(time_s)
    gaps = np.nonzero(dt > factor * np.median(dt))[0] + 1
    nan_row = np.full((len(gaps),) + values.shape[1:], np.nan)
    return (np.insert(time_s.astype(float), gaps, np.nan),
            np.insert(values.astype(float), gaps, nan_row, axis=0))


def errors_file_name(name):
    """The same rule as ins_ndt_fdie::errorsCsvFileName."""
    return "errors_" + re.sub(r"[^A-Za-z0-9._-]", "_", name) + ".csv"


def read_errors(errors_dir, name):
    path = os.path.join(errors_dir, errors_file_name(name))
    if not os.path.isfile(path):
        raise InputError(f"errors of '{name}': {path}: no such file (run `ins_ndt_fdie eval` "
                         f"with --out {errors_dir} first)")
    with open(path, encoding="utf-8") as file:
        header = file.readline().strip().split(",")
    if tuple(header) != ERROR_COLUMNS:
        raise InputError(f"errors of '{name}': {path}: header is not {','.join(ERROR_COLUMNS)}")
    table = load_table(path, len(ERROR_COLUMNS), ",", f"errors of '{name}':", header_lines=1)
    return dict(zip(ERROR_COLUMNS, table.T))


def read_bands(path):
    """[(start_s, end_s, label)] from a CSV with the header start_s,end_s,label."""
    if not os.path.isfile(path):
        raise InputError(f"bands {path}: no such file")
    bands = []
    with open(path, newline="", encoding="utf-8") as file:
        rows = csv.DictReader(file)
        if rows.fieldnames is None or not {"start_s", "end_s", "label"} <= set(rows.fieldnames):
            raise InputError(f"bands {path}: the header must have start_s,end_s,label")
        for line_no, row in enumerate(rows, start=2):
            try:
                bands.append((float(row["start_s"]), float(row["end_s"]), row["label"] or ""))
            except (TypeError, ValueError):
                raise InputError(f"bands {path}:{line_no}: start_s and end_s must be numbers") \
                    from None
    return bands


def parse_estimate(spec):
    """NAME=FILE or FILE (named by its stem), split as `ins_ndt_fdie eval` splits it."""
    if "=" in spec and not os.path.isfile(spec):
        name, path = spec.split("=", 1)
        if not name or not path:
            raise InputError(f"--estimate needs NAME=FILE or FILE, got '{spec}'")
        return name, path
    return os.path.splitext(os.path.basename(spec))[0], spec


def rmse(values):
    finite = values[np.isfinite(values)]
    return float(np.sqrt(np.mean(finite ** 2))) if finite.size else float("nan")


def plot_trajectories(reference_enu, estimates_enu, title, path):
    figure, axes = plt.subplots(figsize=(8, 8))
    axes.plot(reference_enu[:, 0], reference_enu[:, 1], color="black", linewidth=2.0,
              label="reference")
    axes.plot(reference_enu[0, 0], reference_enu[0, 1], "o", color="black", label="start")
    for name, enu in estimates_enu:
        axes.plot(enu[:, 0], enu[:, 1], linewidth=1.0, label=name)
    axes.set_aspect("equal", adjustable="datalim")
    axes.set_xlabel("East [m]")
    axes.set_ylabel("North [m]")
    axes.set_title(f"{title}: trajectories (ENU at the reference start)")
    axes.grid(True, alpha=0.3)
    axes.legend(loc="best")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def shade_bands(axes, bands, time_zero_s, band_colors):
    for start_s, end_s, label in bands:
        axes.axvspan(start_s - time_zero_s, end_s - time_zero_s, color=band_colors[label],
                     alpha=0.2, linewidth=0)


def plot_errors_vs_time(errors_by_name, bands, time_zero_s, title, path):
    figure, all_axes = plt.subplots(len(errors_by_name), 1, sharex=True, squeeze=False,
                                    figsize=(12, 2.6 * len(errors_by_name) + 0.8))
    labels = sorted({label for _, _, label in bands})
    palette = plt.get_cmap("tab10")
    band_colors = {label: palette((i + 3) % 10) for i, label in enumerate(labels)}
    for axes, (name, errors) in zip(all_axes[:, 0], errors_by_name):
        shade_bands(axes, bands, time_zero_s, band_colors)
        relative_time_s, horizontal_m = break_at_gaps(errors["time_s"] - time_zero_s,
                                                      errors["horizontal_m"])
        _, up_m = break_at_gaps(errors["time_s"], errors["up_m"])
        axes.plot(relative_time_s, horizontal_m, color="tab:blue", linewidth=1.0, label="2D")
        axes.plot(relative_time_s, up_m, color="tab:orange", linewidth=1.0, label="U (signed)")
        axes.axhline(0.0, color="gray", linewidth=0.5)
        axes.set_ylabel("error [m]")
        axes.set_title(f"{name}: 2D RMSE {rmse(errors['horizontal_m']):.2f} m, "
                       f"U RMSE {rmse(errors['up_m']):.2f} m", fontsize=10)
        axes.grid(True, alpha=0.3)
        handles, names = axes.get_legend_handles_labels()
        handles += [Patch(color=band_colors[b], alpha=0.2) for b in labels]
        axes.legend(handles, names + labels, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                    fontsize=8)
    all_axes[-1, 0].set_xlabel("time since the reference start [s]")
    figure.suptitle(f"{title}: errors vs time")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def plot_rmse_bars(errors_by_name, title, path):
    names = [name for name, _ in errors_by_name]
    rmse_2d = [rmse(errors["horizontal_m"]) for _, errors in errors_by_name]
    rmse_3d = [rmse(errors["spatial_m"]) for _, errors in errors_by_name]
    positions = np.arange(len(names))
    width = 0.38
    figure, axes = plt.subplots(figsize=(max(5.0, 1.6 * len(names) + 2.0), 4.5))
    for offset, values, label in ((-width / 2, rmse_2d, "2D"), (width / 2, rmse_3d, "3D")):
        bars = axes.bar(positions + offset, values, width, label=label)
        axes.bar_label(bars, fmt="%.2f", fontsize=8)
    axes.set_xticks(positions)
    axes.set_xticklabels(names, rotation=15 if len(names) > 3 else 0)
    axes.set_ylabel("RMSE [m]")
    axes.set_title(f"{title}: position RMSE")
    axes.grid(True, axis="y", alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0].replace("@brief ", ""))
    parser.add_argument("--reference", required=True, help="reference-format CSV")
    parser.add_argument("--estimate", required=True, action="append",
                        help="[NAME=]FILE, .csv (reference format) or .tum; repeatable")
    parser.add_argument("--errors-dir", required=True, help="folder of errors_<NAME>.csv")
    parser.add_argument("--out", required=True, help="folder for the PNG files")
    parser.add_argument("--bands", help="CSV start_s,end_s,label of intervals to shade")
    parser.add_argument("--title", default="Evaluation", help="prefix of the figure titles")
    return parser.parse_args(argv)


def main(argv):
    args = parse_arguments(argv)
    try:
        ref_time_s, ref_lat, ref_lon, ref_height = read_reference_format(args.reference,
                                                                         "reference")
        origin = (ref_lat[0], ref_lon[0], ref_height[0])
        reference_enu = enu_from_geodetic(ref_lat, ref_lon, ref_height, origin)
        estimates = [parse_estimate(spec) for spec in args.estimate]
        estimates_enu = [(name, break_at_gaps(*read_trajectory_enu(path, origin,
                                                                   f"estimate '{name}'"))[1])
                         for name, path in estimates]
        errors_by_name = [(name, read_errors(args.errors_dir, name)) for name, _ in estimates]
        bands = read_bands(args.bands) if args.bands else []
        os.makedirs(args.out, exist_ok=True)
    except (InputError, OSError) as error:
        print(f"plot_report.py: {error}", file=sys.stderr)
        return 1
    plot_trajectories(reference_enu, estimates_enu, args.title,
                      os.path.join(args.out, "trajectory.png"))
    plot_errors_vs_time(errors_by_name, bands, ref_time_s[0], args.title,
                        os.path.join(args.out, "errors_vs_time.png"))
    plot_rmse_bars(errors_by_name, args.title, os.path.join(args.out, "rmse.png"))
    print(f"plot_report.py: wrote trajectory.png, errors_vs_time.png, rmse.png to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
