"""Suite files: entries of every form, strict validation, generated worlds written once."""

import hashlib

import pytest

from ffs_bullet.errors import InputError
from ffs_bullet.worldgen import generate
from ffs_bullet.worldgen.suite import SUITES_DIR, load_suite, parse_suite, resolve_suite, suite_names


def write(tmp_path, text, name="s.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_every_kind_of_entry(tmp_path):
    (tmp_path / "mine.yaml").write_text((SUITES_DIR.parent / "corridor.yaml").read_text().replace(
        "name: corridor", "name: my_corridor"))
    path = write(tmp_path, """
name: mixed
sources: [A]
worlds:
  - steinman6
  - {world: office, sources: [B, C]}
  - mine.yaml
  - {generate: {kind: hall, seed: 2}, sources: all}
""")
    suite = load_suite(path, tmp_path / "out" / "worlds")
    assert [w.name for w in suite.worlds] == ["steinman6", "office", "my_corridor", "hall_2"]
    assert [w.sources for w in suite.worlds] == [("A",), ("B", "C"), ("A",), ("A", "B", "C")]
    assert [w.kind for w in suite.worlds] == ["shipped", "shipped", "file", "hall"]
    assert suite.kinds == ("shipped", "file", "hall")
    gen = suite.worlds[3]
    written = tmp_path / "out" / "worlds" / "hall_2.yaml"
    assert gen.world == str(written.resolve()) and gen.seed == 2
    assert written.read_text() == generate("hall", 2).text
    assert gen.digest == hashlib.sha256(written.read_text().encode()).hexdigest()[:16]
    assert suite.worlds[2].world == str((tmp_path / "mine.yaml").resolve())
    assert suite.find("office").sources == ("B", "C") and suite.find("nope") is None


@pytest.mark.parametrize("body,needle", [
    ("worlds: [steinman6]\nnmae: x", "unknown key (did you mean 'name'?)"),
    ("name: x\nworlds: []", "worlds: expected at least 1 entry"),
    ("name: x\nworlds: [{world: office, generate: {kind: hall, seed: 1}}]", "worlds[0]: expected exactly one of"),
    ("name: x\nworlds: [{generate: {kind: halls, seed: 1}}]", "unknown value 'halls' (did you mean 'hall'?)"),
    ("name: x\nworlds: [{generate: {kind: hall, seed: -1}}]", "worlds[0].generate.seed: expected a value >= 0"),
    ("name: x\nworlds: [{generate: {kind: hall}}]", "worlds[0].generate.seed: missing required key"),
    ("name: x\nworlds: [{world: office, sources: [Z]}]", "worlds[0].sources: unknown source 'Z'"),
    ("name: x\nsources: [D]\nworlds: [office, steinman6]", "sources: unknown source 'D'; world 'steinman6'"),
    ("name: x\nworlds: [office, {world: office, sources: [A]}]", "world 'office' is already in the suite"),
    ("name: x\nworlds: [stienman6]", "unknown world 'stienman6' (did you mean 'steinman6'?)"),
    ("name: x\nworlds: [nowhere/w.yaml]", "world file not found"),
    ("name: x\nworlds: [{world: office, sources: [A, A]}]", "expected 'all' or a list of distinct source names"),
])
def test_bad_suites_are_one_line_errors_naming_the_key(tmp_path, body, needle):
    with pytest.raises(InputError) as err:
        load_suite(write(tmp_path, body), tmp_path / "w")
    assert needle in str(err.value) and "s.yaml" in str(err.value) and "\n" not in str(err.value)


def test_a_different_file_in_the_worlds_folder_is_refused(tmp_path):
    folder = tmp_path / "w"
    folder.mkdir()
    (folder / "office_1.yaml").write_text("# another generator version\n")
    with pytest.raises(InputError, match="holds another version of generated world office_1"):
        parse_suite({"name": "x", "worlds": [{"generate": {"kind": "office", "seed": 1}}]}, "x.yaml", tmp_path, folder)


def test_shipped_suites(tmp_path):
    assert {"generated", "paper"} <= set(suite_names())
    assert resolve_suite("paper") == SUITES_DIR / "paper.yaml"
    with pytest.raises(InputError, match="did you mean 'paper'"):
        resolve_suite("papre")
    paper = load_suite(resolve_suite("paper"), tmp_path)
    assert [(w.name, w.sources) for w in paper.worlds] == [("steinman6", ("A", "B", "C"))]
    gen = load_suite(resolve_suite("generated"), tmp_path / "worlds")
    assert len(gen.worlds) >= 24 and gen.kinds == ("hallway", "office", "hall")
    for kind in gen.kinds:
        assert sum(w.kind == kind for w in gen.worlds) >= 8
    assert len(list((tmp_path / "worlds").glob("*.yaml"))) == len(gen.worlds)
