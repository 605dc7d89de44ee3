"""A small version of the sweep, its outputs and the command line."""

import json

import pytest

from ffs_bullet.analysis.report import COLUMNS, format_table, write_outputs
from ffs_bullet.analysis.study import SweepConfig, run_sweep
from ffs_bullet.cli import main
from ffs_bullet.errors import InputError


def _agree(row, gacrw_tol):
    assert row["ffs_sim"] <= 1.05 * row["ffs_analytic"]
    assert abs(row["gacrw_sim"] / row["gacrw_analytic"] - 1) < gacrw_tol
    assert row["ffs_failure_rate"] == 0 and row["gacrw_failure_rate"] < 0.01


def test_small_sweep_agrees_with_the_analytic_costs_and_ignores_the_worker_count(tmp_path):
    sweep = SweepConfig(vary="k", values=(4, 10), N=60, m=6, trials=300, seed=2)
    rows = run_sweep(sweep)
    assert [r["value"] for r in rows] == [4, 10] and all(r["m"] == 6 and r["trials"] == 300 for r in rows)
    for row in rows:
        _agree(row, gacrw_tol=0.12)
        assert row["gacrw_sim_lo"] < row["gacrw_sim"] < row["gacrw_sim_hi"]
    assert rows[1]["gacrw_sim"] > rows[0]["gacrw_sim"]
    parallel = run_sweep(SweepConfig(vary="k", values=(10,), N=60, m=6, trials=300, seed=2, workers=2))
    assert parallel[0] == rows[1]
    csv_path, png_path = write_outputs(rows, "k", tmp_path / "out")
    assert csv_path.read_text().splitlines()[0] == ",".join(COLUMNS)
    assert png_path.read_bytes()[:4] == b"\x89PNG"
    assert format_table(rows, "k").count("\n") == 3


def test_cli_json_is_the_last_line(capsys, tmp_path):
    code = main(["gradient-field", "--vary", "m", "--N", "40", "--k", "3", "--values", "2,4", "--trials", "40",
                 "--seed", "1", "--out", str(tmp_path), "--json"])
    out, err = capsys.readouterr()
    assert code == 0 and "trial" in err
    doc = json.loads(out.strip().splitlines()[-1])
    assert doc["vary"] == "m" and [p["value"] for p in doc["points"]] == [2, 4]
    for key in ("ffs_sim", "ffs_analytic", "gacrw_sim", "gacrw_analytic", "ffs_failure_rate"):
        assert all(isinstance(p[key], float) for p in doc["points"])
    assert (tmp_path / "gradient_field_m.csv").exists() and (tmp_path / "gradient_field_m.png").exists()


@pytest.mark.parametrize("argv,needle", [
    (["--vary", "x"], "invalid choice"),
    (["--vary", "m", "--values", "2,2.5"], "--values: expected an integer"),
    (["--vary", "m", "--values", "2,40"], "--values: value 40"),
    (["--vary", "k", "--values", "2,81"], "--values: value 81"),
    (["--vary", "m", "--values", "a,b"], "--values: expected a comma-separated list"),
    (["--vary", "m", "--trials", "0"], "--trials"),
    (["--vary", "m", "--workers", "0"], "--workers"),
    (["--vary", "m", "--sigma", "-1"], "--sigma"),
])
def test_bad_arguments_exit_2_with_one_line(capsys, tmp_path, argv, needle):
    assert main(["gradient-field", *argv, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err


def test_sweep_config_rejects_an_unknown_axis():
    with pytest.raises(InputError, match="--vary"):
        SweepConfig(vary="N", values=(2,))


@pytest.mark.parametrize("vary", ["m", "k"])
def test_reduced_figures_reach_the_paper(vary):
    """Figs. 8 and 9 at their end points, 200 trials each: the paper's space (N = 100, k = 15 or
    m = 10), FFS near 40 and below its bound, GACRW's analytic cost inside its simulated 95 %
    interval and growing with m or k."""
    rows = run_sweep(SweepConfig(vary=vary, values=(2, 10), trials=200, seed=1, workers=1))
    for row in rows:
        assert row["ffs_sim"] <= 1.05 * row["ffs_analytic"] and row["ffs_failure_rate"] == 0
        assert row["gacrw_sim_lo"] <= row["gacrw_analytic"] <= row["gacrw_sim_hi"]
    assert rows[-1]["gacrw_sim"] >= 2 * rows[-1]["ffs_sim"] and max(r["ffs_sim"] for r in rows) < 60
    assert rows[0]["gacrw_analytic"] < rows[1]["gacrw_analytic"]


@pytest.mark.slow
@pytest.mark.parametrize("vary", ["m", "k"])
def test_full_figures_reach_the_paper(vary):
    rows = run_sweep(SweepConfig(vary=vary, values=tuple(range(2, 11)), trials=500, seed=1, workers=2))
    for row in rows:
        _agree(row, gacrw_tol=0.15)
    assert rows[-1]["gacrw_sim"] >= 2 * rows[-1]["ffs_sim"]
    assert max(r["ffs_sim"] for r in rows) < 60
