"""The package matches docs/python.md (issue 23): keywords are exactly the declared
options' names (the CLI flags of docs/cli.md with underscores, `robot_radius_m` among
them), unknown keywords are a TypeError naming them, smooth_options are checked even
when nothing is smoothed, a map yaml naming a missing image is FileNotFoundError, the
documented exception types, and `__all__` / `dir(chargenav)` show the API only."""
import math
import re

import numpy as np
import pytest

import chargenav as cn
from conftest import DATA, SOURCE_DIR, run_cli


def declared_flags(table):
    """(flag, default) of every row of a declared-options table of docs/cli.md."""
    text = (SOURCE_DIR / "docs" / "cli.md").read_text()
    body = text.split(f"<!-- declared-options: {table} -->", 1)[1].split("<!-- /declared-options -->", 1)[0]
    rows = re.findall(r"^\| `--([a-z0-9-]+)` \| [^|]* \| ([^|]*) \|", body, flags=re.M)
    assert len(rows) >= 10, body[:400]
    return [(flag, default.strip()) for flag, default in rows]


def literal(text):
    """A table's default as the Python value it documents (None: not a plain literal)."""
    for conv in (int, float):
        try:
            return conv(text)
        except ValueError:
            pass
    if text in ("true", "false"):
        return text == "true"
    return text if re.fullmatch(r"[a-z_0-9]+", text) else None


def summary(r):
    return (r.found, round(r.length_m, 9), r.expanded, r.path.shape)


def test_every_declared_planner_flag_is_a_keyword(paper20):
    ref = summary(cn.plan(paper20))
    checked = 0
    for flag, default in declared_flags("cli-planner"):
        kw = flag.replace("-", "_")
        value = literal(default)
        if kw in ("planner", "reading") or value is None:
            # Explicit arguments, or a default that is not a literal: a wrong value must
            # be refused naming the keyword (never "unexpected keyword argument").
            with pytest.raises((TypeError, ValueError)) as e:
                cn.plan(paper20, **{kw: object()})
            assert "unexpected keyword" not in str(e.value), (kw, str(e.value))
            continue
        # The documented default changes nothing.
        assert summary(cn.plan(paper20, **{kw: value})) == ref, (kw, value)
        checked += 1
    assert checked >= 10


def test_every_declared_smoothing_flag_is_a_smooth_options_key(paper20):
    ref = cn.plan(paper20, smooth="bezier")
    checked = 0
    for flag, default in declared_flags("cli-smoothing"):
        assert flag.startswith("smooth-"), flag
        key = flag[len("smooth-"):].replace("-", "_")
        value = literal(default)
        if value is None:
            with pytest.raises((TypeError, ValueError)) as e:
                cn.plan(paper20, smooth="bezier", smooth_options={key: object()})
            assert "unexpected keyword" not in str(e.value), (key, str(e.value))
            continue
        r = cn.plan(paper20, smooth="bezier", smooth_options={key: value})
        assert np.array_equal(r.path, ref.path), (key, value)
        checked += 1
    assert checked >= 5


def test_robot_radius_m_is_the_cli_flag(paper20):
    # docs/python.md: the keyword is the flag --robot-radius-m with underscores.
    cli = run_cli("plan", DATA / "maps" / "paper_20x20.txt", "--robot-radius-m", "0.3", "--json")
    for r in (cn.plan(paper20, robot_radius_m=0.3), cn.plan(paper20, None, None, "improved", 0.3),
              cn.Planner(paper20, robot_radius_m=0.3).plan()):
        assert r.options["robot_radius_m"] == 0.3
        assert math.isclose(r.length_m, cli["length_m"], rel_tol=1e-12)
        assert r.expanded == cli["expanded"]
    rows = cn.compare(paper20, robot_radius_m=0.3)
    improved = next(row for row in rows if row.planner == "improved")
    assert math.isclose(improved.length_m, cli["length_m"], rel_tol=1e-12)


@pytest.mark.parametrize("call", ["plan", "Planner", "compare"])
def test_unknown_keywords_are_a_type_error_naming_them(paper20, call):
    fn = getattr(cn, call)
    with pytest.raises(TypeError) as e:
        fn(paper20, bogus=1, w9_min=2.0)
    assert "'bogus'" in str(e.value) and "'w9_min'" in str(e.value), str(e.value)
    # The old spelling: refused, with the declared name in the message.
    with pytest.raises(TypeError, match=r"'robot_radius'.*robot_radius_m"):
        fn(paper20, robot_radius=0.3)


def test_smooth_options_are_checked_even_without_smoothing(paper20):
    for smooth in ("none", "bezier"):
        with pytest.raises(TypeError, match="'bogus'"):
            cn.plan(paper20, smooth=smooth, smooth_options={"bogus": 1})
        with pytest.raises(TypeError, match="'bogus'"):
            cn.Planner(paper20).plan(smooth=smooth, smooth_options={"bogus": 1})
        with pytest.raises(ValueError, match="min_turning_radius_m"):
            cn.plan(paper20, smooth=smooth, smooth_options={"min_turning_radius_m": -1.0})
    with pytest.raises(TypeError, match="'bogus'"):
        cn.compare(paper20, smooth_options={"bogus": 1})
    # A valid dict with smooth='none' still plans the grid path.
    r = cn.plan(paper20, smooth="none", smooth_options={"min_turning_radius_m": 1.0})
    assert r.smoothing is None and np.array_equal(r.path, r.grid_path)


YAML = "image: {image}\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"


def test_yaml_naming_a_missing_image_is_file_not_found(tmp_path):
    y = tmp_path / "map.yaml"
    y.write_text(YAML.format(image="gone.pgm"))
    with pytest.raises(FileNotFoundError) as e:
        cn.load_map(str(y))
    assert e.value.filename == str(tmp_path / "gone.pgm")
    # The message is the library's: the yaml, the line of `image`, the resolved path.
    assert f"{y}:1:" in str(e.value) and "gone.pgm" in str(e.value)
    # The same yaml naming an image that exists but is not a PGM: a ParseError, not "not found".
    (tmp_path / "bad.pgm").write_bytes(b"P9 what\n")
    y.write_text(YAML.format(image="bad.pgm"))
    with pytest.raises(cn.ParseError) as p:
        cn.load_map(str(y))
    assert not isinstance(p.value, FileNotFoundError)
    # And a good one loads (the yaml is fine apart from the image).
    (tmp_path / "ok.pgm").write_bytes(b"P5 2 2 255\n" + bytes([254, 0, 254, 254]))
    y.write_text(YAML.format(image="ok.pgm"))
    assert cn.load_map(str(y)).shape == (2, 2)


def test_documented_exception_types(tmp_path, paper20):
    # docs/python.md, "Errors".
    assert issubclass(cn.ParseError, ValueError)
    assert issubclass(cn.NoPathError, RuntimeError)
    with pytest.raises(FileNotFoundError):
        cn.load_map(str(tmp_path / "none.map"))
    (tmp_path / "bad.map").write_text("type octile\nheight x\n")
    with pytest.raises(cn.ParseError) as e:
        cn.load_map(str(tmp_path / "bad.map"))
    assert e.value.file == str(tmp_path / "bad.map") and e.value.line >= 1
    with pytest.raises(ValueError):
        cn.plan(paper20, heuristic_weight=-1.0)
    walled = cn.GridMap.from_numpy(np.array([[0, 1, 0]] * 3, bool))
    with pytest.raises(cn.NoPathError):
        cn.plan(walled, (0, 1), (2, 1), cells=True)


def test_all_lists_the_api_and_nothing_leaks():
    public = {n for n in dir(cn) if not n.startswith("_")}
    assert set(cn.__all__) <= public, set(cn.__all__) - public
    assert public == set(cn.__all__), sorted(public ^ set(cn.__all__))
    for leaked in ("Any", "Dict", "List", "Optional", "Sequence", "Iterable", "csv", "io", "json", "os",
                   "annotations"):
        assert leaked not in public, leaked
    assert "write_viewer" in cn.__all__
    ns = {}
    exec("from chargenav import *", ns)
    assert {n for n in ns if not n.startswith("__")} == set(cn.__all__)
