"""Survey files: round trip from the model, the survey sensor, and every validation error."""

import numpy as np
import pytest

from ffs_bullet.errors import InputError
from ffs_bullet.radio import RadioConfig, make_radio_sensor, model_for
from ffs_bullet.radio.stats import SURVEY_CELL_M, grid_cells
from ffs_bullet.radio.survey import load_survey, model_survey, write_survey


@pytest.fixture(scope="module")
def survey(tmp_path_factory, steinman6):
    path = tmp_path_factory.mktemp("survey") / "steinman6.csv"
    return write_survey(path, model_survey(steinman6, steinman6.sources, RadioConfig(), seed=3))


def test_round_trip_keeps_every_cell_and_reading(survey, steinman6):
    cells = load_survey(survey, steinman6)
    grid = grid_cells(steinman6)
    assert set(cells) == {"A", "B", "C"}
    for name, c in cells.items():
        assert np.all(c.count == RadioConfig().readings_per_position)
        assert {tuple(p) for p in np.round(c.xy, 3)} == {tuple(p) for p in np.round(grid, 3)}
        truth = model_for(steinman6, steinman6.source(name), RadioConfig()).power_dbm(c.xy)
        assert np.abs(c.mean_dbm - truth).mean() < 1.0  # ten noisy readings a cell


def test_model_survey_is_reproducible(steinman6):
    rows = list(model_survey(steinman6, [steinman6.source("C")], RadioConfig(), seed=1))
    assert rows == list(model_survey(steinman6, [steinman6.source("C")], RadioConfig(), seed=1))
    assert rows != list(model_survey(steinman6, [steinman6.source("C")], RadioConfig(), seed=2))


def test_survey_sensor_reads_the_nearest_cell(survey, steinman6):
    sensor = make_radio_sensor(steinman6, steinman6.source("B"), RadioConfig(), survey=survey)
    i = 17
    cell = sensor.cells.xy[i]
    xyz = np.array([cell[0] + 0.2, cell[1] - 0.1, 0.45])
    assert sensor.nearest(xyz) == i
    readings = sensor.read(xyz, np.random.default_rng(0))
    assert len(readings) == 10 and set(readings) <= set(sensor.cells.cell_readings(i))
    assert np.array_equal(readings, sensor.read(xyz, np.random.default_rng(0)))


def test_nearest_cell_prefers_one_on_the_same_side_of_a_wall(tmp_path, make_world):
    # two rooms split by a thin wall at x = 2; the antenna at x = 1.95 is nearer the cell at 2.1
    plan = make_world({"name": "two", "walls": [{"polyline": [[0, 0], [4, 0], [4, 1], [0, 1]], "closed": True},
                                                 {"from": [2, 0], "to": [2, 1], "thickness": 0.02}],
                       "sources": [{"name": "L", "position": [1, 0.5]}, {"name": "R", "position": [3, 0.5]}],
                       "start": {"min_distance": 0.5}})  # 2 m x 1 m rooms: no start 2 m from a source
    path = write_survey(tmp_path / "two.csv", [(1.7, 0.5, "L", -40), (2.1, 0.5, "L", -60)])
    sensor = make_radio_sensor(plan, plan.source("L"), RadioConfig(), survey=path)
    assert sensor.read(np.array([1.95, 0.5, 0.45]), np.random.default_rng(0))[0] == -40


def test_calibration_is_fitted_from_the_survey(survey, steinman6):
    for name in "ABC":
        fitted = make_radio_sensor(steinman6, steinman6.source(name), RadioConfig(), survey=survey).calibration
        assert fitted.d0 == 1.0
        assert fitted.p0_dbm == pytest.approx(model_for(steinman6, steinman6.source(name), RadioConfig())
                                              .calibration.p0_dbm, abs=2.0)


def test_a_survey_drives_a_trial(survey):
    from ffs_bullet.experiments.trial import TrialSettings, TrialSpec, run_trial

    spec = TrialSpec(world="steinman6", source="A", controller="ga", seed=4)
    a = run_trial(spec, TrialSettings(survey=str(survey)))
    b = run_trial(spec, TrialSettings(survey=str(survey)))
    model = run_trial(spec)
    assert a.reason and a.final_pose == b.final_pose
    assert a.final_pose != model.final_pose  # the survey, not the model, drove it


HEADER = "x_m,y_m,source,rss_dbm\n"
GOOD = "5.0,1.0,A,-50\n"
CASES = [
    ("", r"row 1: empty survey"),
    ("xm,y_m,source,rss_dbm\n" + GOOD, r"row 1, column xm: unknown column \(did you mean 'x_m'\?\)"),
    ("x_m,y_m,source,rss_dBm\n" + GOOD, r"row 1, column rss_dBm: unknown column \(did you mean 'rss_dbm'\?\)"),
    ("x_m,y_m,source\n5,1,A\n", r"row 1: missing column rss_dbm"),
    ("x_m,x_m,source,rss_dbm\n" + GOOD, r"row 1, column x_m: duplicate column"),
    (HEADER, r"row 2: no readings"),
    (HEADER + GOOD + "5.0,1.0,A\n", r"row 3: expected 4 fields"),
    (HEADER + "five,1.0,A,-50\n", r"row 2, column x_m: expected a position in metres, got 'five'"),
    (HEADER + "5.0,nan,A,-50\n", r"row 2, column y_m: expected a position in metres, got nan"),
    (HEADER + GOOD + "5.0,1.0,A,NaN\n", r"row 3, column rss_dbm: expected a reading in dBm, got NaN; drop"),
    (HEADER + "5.0,1.0,A,-50dB\n", r"row 2, column rss_dbm: expected a reading in dBm, got '-50dB'"),
    (HEADER + "5.0,1.0,A,45\n", r"row 2, column rss_dbm: expected a reading in dBm within \[-150, 30\], got 45"),
    (HEADER + "5.0,1.0,,-50\n", r"row 2, column source: expected a source name"),
    (HEADER + "5.0,1.0,AA,-50\n", r"row 2, column source: unknown source 'AA' \(did you mean 'A'\?\); world"),
    (HEADER + GOOD + "\n" + "15.0,5.0,B,-50\n", r"row 4, column x_m: cell \(15, 5\) is outside the free space"),
    (HEADER + "500,30,A,-50\n", r"row 2, column x_m: cell \(500, 30\) is outside the free space .* in metres"),
]


@pytest.mark.parametrize("text, message", CASES)
def test_every_validation_error_names_file_row_and_column(tmp_path, steinman6, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(InputError, match=f"^{path}: {message}") as err:
        load_survey(path, steinman6)
    assert "\n" not in str(err.value)


def test_missing_file_and_missing_source(tmp_path, steinman6):
    with pytest.raises(InputError, match="nope.csv: survey file not found"):
        make_radio_sensor(steinman6, steinman6.source("A"), RadioConfig(), survey=tmp_path / "nope.csv")
    path = tmp_path / "a_only.csv"
    path.write_text(HEADER + GOOD)
    with pytest.raises(InputError, match=r"a_only.csv: source: no readings for source 'B'; the survey has A"):
        make_radio_sensor(steinman6, steinman6.source("B"), RadioConfig(), survey=path)


def test_column_order_is_free_and_blank_lines_are_skipped(tmp_path, steinman6):
    path = tmp_path / "order.csv"
    path.write_text("source,rss_dbm,y_m,x_m\n\nA,-50,1.0,5.0\nA,-52,1.0,5.0\n")
    cells = load_survey(path, steinman6)["A"]
    assert cells.xy.tolist() == [[5.0, 1.0]]
    assert cells.mean_dbm == pytest.approx([10 * np.log10((1e-5 + 10 ** -5.2) / 2)])  # a mean of powers


def test_cell_spacing_is_the_paper_s():
    assert SURVEY_CELL_M == pytest.approx(0.6096)
