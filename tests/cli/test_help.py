"""What ``--help`` and ``--version`` tell a newcomer: both forms of controller parameters, where
their names are listed, the default controller, the docs; and a version without heavy imports."""

import subprocess
import sys

import pytest

from ffs_bullet.cli import DOCS_URL, main


def indent(line: str) -> int:
    return len(line) - len(line.lstrip())


def help_of(capsys, *command):
    with pytest.raises(SystemExit) as done:
        main([*command, "--help"])
    assert done.value.code == 0
    return capsys.readouterr().out


@pytest.mark.parametrize("command", ["run", "batch", "record"])
def test_trial_commands_show_both_parameter_forms_and_where_the_names_are(capsys, command):
    text = help_of(capsys, command)
    assert "--param [CONTROLLER.]NAME=VALUE" in text
    assert "ffs-bullet controllers NAME" in text
    flat = " ".join(text.split())
    assert "--params FILE a YAML mapping of NAME: VALUE, or a section per controller" in flat
    lines = text.splitlines()  # the example file keeps its indentation
    at = lines.index(next(line for line in lines if line.strip() == "ffs:"))
    assert lines[at + 1].strip() == "tau_G: 0.2" and indent(lines[at + 1]) == indent(lines[at]) + 2


def test_tune_says_where_parameter_names_are_and_what_it_writes(capsys):
    text = help_of(capsys, "tune")
    assert "ffs-bullet controllers NAME" in text and "OUT/best_params.yaml" in text
    assert "  tune: [eps_hat, tau_G]" in text


def test_run_names_its_default_as_the_papers_algorithm_and_bayes_as_the_strongest(capsys):
    text = " ".join(help_of(capsys, "run").split())
    assert "ffs, the paper's algorithm" in text and "bayes is the strongest searcher shipped" in text
    assert "best controller" not in text


def test_the_top_level_help_names_the_docs(capsys):
    text = " ".join(help_of(capsys).split())
    assert DOCS_URL in text and DOCS_URL.endswith("/docs")


def test_version_imports_no_scientific_or_plotting_module():
    code = ("import io, sys, contextlib; from ffs_bullet.cli import main; out = io.StringIO()\n"
            "with contextlib.redirect_stdout(out): code = main(['--version'])\n"
            "heavy = ('numpy', 'scipy', 'matplotlib', 'shapely', 'pybullet', 'yaml')\n"
            "print(code, out.getvalue().strip(), sorted(m for m in heavy if m in sys.modules))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    from ffs_bullet import __version__

    assert done.stdout.strip() == f"0 ffs-bullet {__version__} []", done.stderr


def test_a_reader_that_stops_early_gets_no_traceback():
    code = "import sys; from ffs_bullet.cli import main; sys.exit(main(sys.argv[1:]))"
    with subprocess.Popen([sys.executable, "-c", code, "controllers"], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE) as proc:
        proc.stdout.close()  # the reader goes away before the command writes
        err = proc.stderr.read().decode()
        proc.wait(timeout=60)
    assert "Traceback" not in err and "BrokenPipeError" not in err, err
    assert proc.returncode == 1
