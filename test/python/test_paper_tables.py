"""scripts/paper_tables.py: the paper's statistics of known errors, improvements, segments."""
import subprocess

from conftest import SOURCE_DIR

HEADER = "time_s,east_m,north_m,up_m,along_m,cross_m,horizontal_m,spatial_m\n"


def write_errors(directory, name, rows):
    with open(directory / f"errors_{name}.csv", "w") as f:
        f.write(HEADER)
        for t, east, north, up in rows:
            horizontal = (east ** 2 + north ** 2) ** 0.5
            spatial = (horizontal ** 2 + up ** 2) ** 0.5
            f.write(f"{t},{east},{north},{up},{north},{east},{horizontal},{spatial}\n")


def test_tables_have_the_known_rmse_improvement_and_per_segment_rows(tmp_path):
    # Baseline: 2D errors 3, 4 m (RMSE sqrt(12.5)); candidate: 0, 2 m (RMSE sqrt(2)).
    write_errors(tmp_path, "base", [(10.0, 3.0, 0.0, 0.0), (20.0, 0.0, 4.0, 0.0)])
    write_errors(tmp_path, "cand", [(10.0, 0.0, 0.0, 0.0), (20.0, 0.0, -2.0, 0.0)])
    with open(tmp_path / "segments.csv", "w") as f:
        f.write("start_s,end_s,label\n0,15,canyon\n15,30,tunnel\n")
    out = subprocess.run(
        ["/usr/bin/python3", str(SOURCE_DIR / "scripts" / "paper_tables.py"), "--run-dir",
         str(tmp_path), "--segments", str(tmp_path / "segments.csv"), "--baseline", "base",
         "--row", "B=base", "--row", "C=cand"],
        check=True, capture_output=True, text=True).stdout
    improvement = (12.5 ** 0.5 - 2 ** 0.5) / 12.5 ** 0.5 * 100.0  # 60.0 %
    assert f"| C (cand) | {2 ** 0.5:.3f} | {2 ** 0.5:.3f} | {improvement:.1f} |" in out
    assert "| Max | 3.000 | 4.000 | 0.000 |" in out  # baseline's |E|, |N|, |U|
    assert "| canyon | 3.000 (0) | 0.000 (100) |" in out
    assert "| tunnel | 4.000 (0) | 2.000 (50) |" in out


def test_missing_errors_files_are_an_error_naming_the_folder(tmp_path):
    result = subprocess.run(
        ["/usr/bin/python3", str(SOURCE_DIR / "scripts" / "paper_tables.py"), "--run-dir",
         str(tmp_path)], capture_output=True, text=True)
    assert result.returncode == 1
    assert str(tmp_path) in result.stderr
