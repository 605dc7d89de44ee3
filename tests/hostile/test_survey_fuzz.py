"""Hostile input: random and mutated survey CSVs either load or fail with the one-line InputError."""

from datetime import timedelta

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ffs_bullet.errors import InputError
from ffs_bullet.radio.survey import load_survey
from ffs_bullet.world import load_world

PLAN = load_world("corridor")
GOOD = "x_m,y_m,source,rss_dbm\n3.0,1.0,A,-50\n3.6,1.0,A,-51\n4.2,1.0,B,-60\n"


def loads_or_refuses(tmp_path, text: str, name: str = "fuzz.csv"):
    path = tmp_path / name
    path.write_bytes(text.encode("utf-8", "surrogatepass") if isinstance(text, str) else text)
    try:
        cells = load_survey(path, PLAN)
    except InputError as exc:
        message = str(exc)
        assert "\n" not in message and name in message, message
        return None
    assert cells and set(cells) <= set(PLAN.source_names)
    return cells


cell = st.one_of(st.text(max_size=6), st.floats(allow_nan=True, allow_infinity=True).map(repr),
                 st.integers(-10**9, 10**9).map(str), st.sampled_from(["A", "B", "Z", "", "nan", "-inf", "1e308"]))


@settings(max_examples=150, deadline=timedelta(seconds=10), suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.lists(cell, min_size=0, max_size=6), max_size=6))
def test_random_tables(tmp_path, rows):
    text = "\n".join(",".join(r) for r in rows)
    loads_or_refuses(tmp_path, text)


@settings(max_examples=200, deadline=timedelta(seconds=10), suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.integers(0, len(GOOD) - 1), st.integers(0, 8), st.text(max_size=4))
def test_mutated_survey(tmp_path, at, cut, insert):
    text = GOOD[:at] + insert + GOOD[at + cut:]
    loads_or_refuses(tmp_path, text)


def test_binary_garbage_and_empty_files(tmp_path):
    for i, data in enumerate([b"", b"\x00\x01\x02", b"\xff\xfe\xfa", b"x_m,y_m\n"]):
        path = tmp_path / f"g{i}.csv"
        path.write_bytes(data)
        with pytest.raises(InputError) as err:
            load_survey(path, PLAN)
        assert f"g{i}.csv" in str(err.value) and "\n" not in str(err.value)


def test_the_good_survey_loads(tmp_path):
    assert set(loads_or_refuses(tmp_path, GOOD)) == {"A", "B"}
