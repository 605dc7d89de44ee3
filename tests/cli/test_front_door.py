"""A newcomer's first minutes: one spelling per option, defaults shown, clear errors before any
work, and no PyBullet banner."""

import argparse
import json
import os
import subprocess
import sys

import pytest

from ffs_bullet.cli import build_parser, main
from ffs_bullet.cli.common import sources_of
from ffs_bullet.world import parse_world

ONE_SOURCE = {"name": "one_source", "walls": [{"polyline": [[0, 0], [8, 0], [8, 3], [0, 3]], "closed": True}],
              "sources": [{"name": "S", "position": [7, 1.5]}]}


def errors(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, [line for line in err.splitlines() if line.strip()], out


@pytest.mark.parametrize("make", [lambda tmp: tmp / "file.txt", lambda tmp: tmp / "file.txt" / "below"])
@pytest.mark.parametrize("command", [["run", "--world", "corridor", "--controller", "oracle"],
                                     ["batch", "--world", "corridor", "--controllers", "oracle", "--trials", "1"],
                                     ["record", "--world", "corridor", "--controller", "oracle"],
                                     ["rss-map", "--world", "corridor"]])
def test_an_unusable_out_is_one_line_exit_2_before_any_work(capsys, tmp_path, command, make):
    (tmp_path / "file.txt").write_text("x")
    code, err, out = errors(capsys, *command, "--out", str(make(tmp_path)))
    assert code == 2 and len(err) == 1 and "Traceback" not in err[0]
    assert err[0].startswith(f"ffs-bullet: error: {make(tmp_path)}: --out: ")
    assert ("is a file" if make(tmp_path).name == "file.txt" else "lies under a file") in err[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file.txt"]  # nothing was written anywhere


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write into any folder")
def test_a_folder_without_write_permission_is_refused(capsys, tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    code, err, _ = errors(capsys, "run", "--world", "corridor", "--out", str(locked / "x"))
    assert code == 2 and len(err) == 1 and "cannot write here" in err[0]


def test_gui_without_a_display_is_exit_2(capsys, tmp_path, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    code, err, _ = errors(capsys, "run", "--gui", "--world", "corridor", "--out", str(tmp_path))
    assert code == 2 and len(err) == 1 and "--gui: no display" in err[0]
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("command", [["run"], ["batch", "--controllers", "ffs,gacrw"]])
def test_a_parameter_in_the_wrong_case_gets_its_right_spelling(capsys, tmp_path, command):
    code, err, _ = errors(capsys, *command, "--param", "tau_c=0.7", "--out", str(tmp_path))
    assert code == 2 and len(err) == 1 and "did you mean 'tau_C'?" in err[0]


def test_parser_errors_carry_one_prefix(capsys):
    code, err, _ = errors(capsys, "run", "--seed", "x")
    assert code == 2 and err == ["ffs-bullet: error: run: argument --seed: invalid int value: 'x'"]
    code, err, _ = errors(capsys, "nosuch")
    assert code == 2 and len(err) == 1 and err[0].startswith("ffs-bullet: error: argument COMMAND: invalid choice")


def test_every_help_names_worlds_controllers_and_defaults():
    parser = build_parser()
    commands = parser._subparsers._group_actions[0].choices
    for name in ("run", "batch", "record"):
        text = " ".join(commands[name].format_help().split())
        for needle in ("corridor", "office", "steinman6", "ffs", "gacrw", "tgs", "chemotaxis", "oracle",
                       "package.module:Class", "(default: steinman6)", "(default: 0)"):
            assert needle in text, (name, needle)
    for name, command in commands.items():
        for action in command._actions:
            if action.option_strings and action.default not in (None, False, "==SUPPRESS=="):
                assert "default" in command._get_formatter()._get_help_string(action), (name, action.dest)
            elif action.option_strings and action.default is None and action.nargs != 0 and not action.required \
                    and not isinstance(action, argparse._AppendAction):  # a repeatable option has no default
                assert "default" in (action.help or ""), (name, action.dest)


def test_workers_default_to_the_cpu_count():
    parser = build_parser()
    for name in ("batch", "tune", "gradient-field", "bench"):
        argv = [name, "--vary", "m"] if name == "gradient-field" else [name]
        assert parser.parse_args(argv).workers == (os.cpu_count() or 1)


def test_sources_are_one_name_a_list_or_all_and_default_to_the_first():
    plan = parse_world({**ONE_SOURCE, "sources": [{"name": "S", "position": [7, 1.5]},
                                                  {"name": "T", "position": [1, 1.5]}]}, "two.yaml")
    assert sources_of(plan, None) == ["S"]
    assert sources_of(plan, "T") == ["T"]
    assert sources_of(plan, "T, S") == ["T", "S"]
    assert sources_of(plan, "all") == ["S", "T"]
    with pytest.raises(ValueError, match="unknown source 'U'"):
        sources_of(plan, "S,U")
    args = build_parser().parse_args(["batch", "--sources", "S,T"])
    assert args.source == "S,T"


def test_a_one_source_world_runs_without_naming_its_source(capsys, tmp_path):
    world = tmp_path / "one.yaml"
    world.write_text(json.dumps(ONE_SOURCE))
    assert main(["run", "--world", str(world), "--controller", "oracle", "--out", str(tmp_path / "o"), "--json"]) == 0
    d = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert d["source"] == "S" and d["success"]


def test_no_pybullet_banner_from_the_command_or_its_batch_workers(tmp_path):
    code = "import sys; from ffs_bullet.cli import main; sys.exit(main(sys.argv[1:]))"
    done = subprocess.run([sys.executable, "-c", code, "batch", "--world", "corridor", "--controllers", "oracle",
                           "--trials", "2", "--workers", "2", "--out", str(tmp_path), "--no-progress"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "build time" not in done.stderr + done.stdout
    import_only = subprocess.run([sys.executable, "-c", "import pybullet"], capture_output=True, text=True)
    assert "build time" in import_only.stderr  # the banner this guards against is real
