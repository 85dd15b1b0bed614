"""Params: one attribute per library parameter, the library's parsing, ranges and messages."""

import copy
import pickle

import pytest

import skelgraph
from conftest import cli_error, run_cli


def test_every_parameter_is_an_attribute():
    table = skelgraph.Params.table()
    names = [row["name"] for row in table]
    # the CLI lists the same parameters (one per line, name first)
    listed = run_cli("params").stdout
    for name in names:
        assert name in listed
    p = skelgraph.Params()
    assert list(p.to_dict()) == names
    for row in table:
        value = getattr(p, row["name"])
        assert value == row["default"]
        expected_type = {"float": float, "int": int, "bool": bool}[row["type"]]
        assert type(value) is expected_type, row["name"]
        assert row["doc"] in getattr(skelgraph.Params, row["name"]).__doc__


def test_defaults_are_the_papers_maze_values():
    p = skelgraph.Params()
    assert p.search_margin == 0.25
    assert p.sampling_density == 100
    assert p.floor_check is True


def test_set_and_get():
    p = skelgraph.Params()
    p.search_margin = 0.3
    p.sampling_density = 120
    p.floor_check = False
    p.max_ray_length = 5  # an int for a float field
    assert (p.search_margin, p.sampling_density, p.floor_check) == (0.3, 120, False)
    assert p.max_ray_length == 5.0 and isinstance(p.max_ray_length, float)
    p.resolution = "0.1"  # text, parsed like --set
    p.artificial_floor = "off"
    assert p.resolution == 0.1 and p.artificial_floor is False
    p.validate()


def test_presets():
    presets = skelgraph.Params.presets()
    assert "maze" in presets and "cave" in presets
    for name in presets:
        assert skelgraph.Params.preset(name) == skelgraph.Params(name)
    cave = skelgraph.Params.preset("cave")
    assert cave.floor_check is False
    assert skelgraph.Params("cave", search_margin=0.3).search_margin == 0.3


def test_unknown_preset_has_the_cli_message(maze_pcd, workdir):
    with pytest.raises(ValueError) as e:
        skelgraph.Params.preset("nope")
    assert str(e.value) == cli_error("build", maze_pcd, "-o", workdir / "x.json", "--preset", "nope")
    with pytest.raises(ValueError):
        skelgraph.Params("nope")


@pytest.mark.parametrize(
    "name, value, cli_value",
    [
        ("search_margin", -1.0, "-1"),
        ("search_margin", 5.5, "5.5"),
        ("sampling_density", 5, "5"),
        ("frontier_split_threshold", 0.5, "0.5"),
        ("max_nodes", 0, "0"),
        ("resolution", float("nan"), "nan"),
    ],
)
def test_out_of_range_has_the_cli_message(maze_pcd, workdir, name, value, cli_value):
    p = skelgraph.Params()
    before = getattr(p, name)
    with pytest.raises(ValueError) as e:
        setattr(p, name, value)
    assert getattr(p, name) == before  # unchanged
    expected = cli_error("build", maze_pcd, "-o", workdir / "x.json", "--set", f"{name}={cli_value}")
    assert str(e.value) == expected
    with pytest.raises(ValueError):
        skelgraph.Params(**{name: value})


@pytest.mark.parametrize(
    "name, value, cli_value",
    [
        ("sampling_density", 1.5, "1.5"),
        ("search_margin", "abc", "abc"),
        ("floor_check", "maybe", "maybe"),
    ],
)
def test_unparsable_values_have_the_cli_message(maze_pcd, workdir, name, value, cli_value):
    with pytest.raises(ValueError) as e:
        setattr(skelgraph.Params(), name, value)
    expected = cli_error("build", maze_pcd, "-o", workdir / "x.json", "--set", f"{name}={cli_value}")
    assert str(e.value) == expected


def test_unknown_name():
    with pytest.raises(ValueError, match="did you mean 'search_margin'"):
        skelgraph.Params(serch_margin=0.3)
    with pytest.raises(AttributeError):
        skelgraph.Params().serch_margin = 0.3


def test_wrong_type():
    with pytest.raises(TypeError, match="parameter 'search_margin'"):
        skelgraph.Params().search_margin = [0.3]


def test_cross_field_rules_in_validate():
    p = skelgraph.Params(search_margin=3.0)
    with pytest.raises(ValueError, match="max_expansion_ray_length"):
        p.validate()


def test_copy_replace_pickle_repr():
    p = skelgraph.Params("maze", search_margin=0.3)
    q = p.replace(search_margin=0.35)
    assert (p.search_margin, q.search_margin) == (0.3, 0.35)
    assert copy.copy(p) == p and copy.deepcopy(p) == p and p.copy() == p
    assert pickle.loads(pickle.dumps(p)) == p
    assert p != q and p != "maze"
    assert repr(p).startswith("Params(resolution=0.2, search_margin=0.3,")
