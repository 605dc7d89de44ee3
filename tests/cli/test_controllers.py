"""``ffs-bullet controllers [NAME]``: every controller with its line and privilege, one
controller's parameters with their declared defaults, ranges and help."""

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from ffs_bullet.cli import main
from ffs_bullet.controllers import Controller
from ffs_bullet.controllers.params import parse_overrides, rows
from ffs_bullet.controllers.registry import CONTROLLERS, summary
from ffs_bullet.errors import InputError
from ffs_bullet.experiments.options import controller_params


def cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, [line for line in err.splitlines() if line.strip()]


def test_the_list_names_every_shipped_controller_and_marks_the_references_privileged(capsys):
    code, out, _ = cli(capsys, "controllers", "--json")
    entries = json.loads(out.strip().splitlines()[-1])["controllers"]
    assert code == 0
    assert [e["name"] for e in entries][:len(CONTROLLERS)] == list(CONTROLLERS)
    assert {e["name"] for e in entries if e["privileged"]} == {"oracle", "bayes-map", "bayes-model"}
    by_name = {e["name"]: e for e in entries}
    assert by_name["oracle"]["summary"] == \
        "The oracle: knows the floor plan and the source, follows the geodesic shortest path."
    # the module docstring's first sentence goes on past "et al. 2009" (a full stop before a digit)
    assert by_name["chemotaxis"]["summary"] == \
        "Simplified bacterial chemotaxis (after Nurzaman et al. 2009): a biased random walk of runs and tumbles."
    assert all(e["summary"] and "\n" not in e["summary"] for e in entries)


def test_the_plain_list_is_a_table(capsys):
    code, out, _ = cli(capsys, "controllers")
    lines = out.splitlines()
    assert code == 0 and lines[0].split() == ["controller", "privileged", "summary"]
    oracle = next(line for line in lines if line.startswith("oracle "))
    assert oracle.split()[1] == "yes" and oracle.index("yes") == lines[0].index("privileged")


def test_one_controller_lists_its_declared_parameters(capsys):
    code, out, _ = cli(capsys, "controllers", "oracle", "--json")
    info = json.loads(out.strip().splitlines()[-1])
    assert code == 0 and info["name"] == "oracle" and info["privileged"] is True
    # as declared in controllers/oracle.py
    assert info["params"] == [{"name": "clearance", "default": 0.3, "low": 0.18, "high": 1.0, "choices": None,
                               "help": "distance (m) the planned path keeps from walls"}]


def test_bayes_lists_every_field_in_order_with_its_bounds(capsys):
    from ffs_bullet.controllers.bayes.controller import BayesParams

    code, out, _ = cli(capsys, "controllers", "bayes", "--json")
    params = json.loads(out.strip().splitlines()[-1])["params"]
    assert code == 0
    assert [p["name"] for p in params] == list(BayesParams.__dataclass_fields__)
    assert params[0] == {"name": "exponent_min", "default": 1.0, "low": 0.8, "high": 2.5, "choices": None,
                         "help": "smallest path-loss exponent hypothesis"}


@pytest.fixture
def own(monkeypatch):
    """tests/controllers/own_search.py importable, as a user's module on PYTHONPATH."""
    monkeypatch.syspath_prepend(str(Path(__file__).resolve().parents[1] / "controllers"))


def test_a_plugged_in_controller_by_import_path(capsys, own):
    code, out, _ = cli(capsys, "controllers", "own_search:Climber", "--json")
    info = json.loads(out.strip().splitlines()[-1])
    assert code == 0 and info["privileged"] is False
    assert info["summary"] == ("A controller written outside the package, as a user would (docs/controllers.md): keep "
                               "going while the RSS rises, turn around (by pi plus a random angle) when it falls.")
    assert [(p["name"], p["default"], p["low"], p["high"]) for p in info["params"]] == [("spread", 0.4, 0.0, math.pi)]


def test_the_plain_parameter_table_shows_ranges(capsys):
    code, out, _ = cli(capsys, "controllers", "oracle")
    lines = out.splitlines()
    assert code == 0 and lines[1].split() == ["parameter", "default", "range", "help"]
    assert lines[2].split()[:4] == ["clearance", "0.3", "[0.18,", "1]"]
    assert "--param oracle.NAME=VALUE" in out


def test_installed_plugins_are_listed_and_one_that_does_not_load_says_why(capsys, own, tmp_path, monkeypatch):
    info = tmp_path / "site" / "ffs_plugin_demo-1.0.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: ffs-plugin-demo\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[ffs_bullet.controllers]\nclimb = own_search:Climber\n"
                                           "broken = no_such_module_here:Thing\n")
    monkeypatch.syspath_prepend(str(info.parent))
    code, out, _ = cli(capsys, "controllers", "--json")
    by_name = {e["name"]: e for e in json.loads(out.strip().splitlines()[-1])["controllers"]}
    assert code == 0 and by_name["climb"]["privileged"] is False
    assert by_name["climb"]["summary"].startswith("A controller written outside the package")
    assert by_name["broken"]["privileged"] is None and "does not load" in by_name["broken"]["summary"]


def test_an_unknown_name_is_one_line_with_a_hint(capsys):
    code, out, err = cli(capsys, "controllers", "bayse")
    assert code == 2 and out == "" and len(err) == 1
    assert err[0].startswith("ffs-bullet: error: unknown controller 'bayse' (did you mean 'bayes'?)")


@dataclass(frozen=True)
class _Plain:
    gain: float = 2.0
    names: tuple = field(default_factory=lambda: ("a", "b"))


def test_fields_without_declarations_have_no_bounds_and_no_help():
    assert rows(_Plain) == [
        {"name": "gain", "default": 2.0, "low": None, "high": None, "choices": None, "help": ""},
        {"name": "names", "default": ("a", "b"), "low": None, "high": None, "choices": None, "help": ""}]


class _Documented(Controller):
    """A search with :data:`RULES` of Smith et al. 2001. It also says more.

    And a second paragraph."""

    Params = _Plain

    def decide(self, obs):
        raise NotImplementedError


def test_the_summary_is_the_first_sentence_with_roles_reduced():
    assert summary(_Documented) == "A search with RULES of Smith et al. 2001."


def test_a_controller_prefix_on_param_names_this_controller():
    assert parse_overrides(["ffs.tau_G=0.2", "zeta_B=50"], "ffs") == {"tau_G": "0.2", "zeta_B": "50"}
    assert parse_overrides(["own_search:Climber.spread=0.1"], "own_search:Climber") == {"spread": "0.1"}
    with pytest.raises(InputError, match="'gacrw' is not the controller here"):
        parse_overrides(["gacrw.eta2=1"], "ffs")
    assert controller_params("oracle", None, ["oracle.clearance=0.5"]) == (("clearance", 0.5),)


def test_run_refuses_another_controllers_parameter_before_any_work(capsys, tmp_path):
    code, _, err = cli(capsys, "run", "--world", "corridor", "--controller", "oracle", "--param", "ffs.tau_G=0.2",
                       "--out", str(tmp_path / "o"))
    assert code == 2 and len(err) == 1 and "'ffs' is not the controller here (oracle)" in err[0]
    assert not (tmp_path / "o").exists()
