"""chargenav.write_viewer (docs/viewer.md, "From a trace file"): the page of a trace file
or of the parsed trace is the one `chargenav simulate --viewer` writes from the same
trace, and a missing, malformed or incomplete trace raises the documented error with
the output left untouched."""
import json

import pytest

import chargenav as cn
from conftest import DATA, run_cli


@pytest.fixture(scope="module")
def traced(tmp_path_factory):
    d = tmp_path_factory.mktemp("viewer")
    run_cli("simulate", DATA / "scenarios" / "paper_moving.yaml", "--trace", d / "t.json", "--viewer",
            d / "cli.html", parse=False)
    return d


def test_path_and_dict_give_the_cli_page(traced):
    cli = (traced / "cli.html").read_text()
    cn.write_viewer(traced / "t.json", traced / "from_path.html")
    cn.write_viewer(json.loads((traced / "t.json").read_text()), str(traced / "from_dict.html"))
    assert (traced / "from_path.html").read_text() == cli
    assert (traced / "from_dict.html").read_text() == cli
    cn.write_viewer(traced / "t.json", traced / "titled.html", title="depot run", step=3, speed=2.0)
    assert "<title>depot run</title>" in (traced / "titled.html").read_text()


def test_bad_traces_raise_and_write_nothing(traced):
    out = traced / "out.html"
    out.write_text("old")
    trace = json.loads((traced / "t.json").read_text())
    del trace["steps"][2]["pose"]
    (traced / "no_pose.json").write_text(json.dumps(trace))
    (traced / "syntax.json").write_text('{\n  "map": {\n    "width": 3,,\n')
    before = sorted(p.name for p in traced.iterdir())
    with pytest.raises(FileNotFoundError) as e:
        cn.write_viewer(traced / "missing.json", out)
    assert e.value.filename == str(traced / "missing.json")
    with pytest.raises(cn.ParseError) as p:
        cn.write_viewer(traced / "syntax.json", out)
    assert p.value.file == str(traced / "syntax.json") and p.value.line == 3
    with pytest.raises(cn.ParseError, match=r"no_pose\.json: trace\.steps\[2\]\.pose: required key is missing"):
        cn.write_viewer(traced / "no_pose.json", out)
    with pytest.raises(ValueError, match=r"trace\.steps\[2\]\.pose"):
        cn.write_viewer(trace, out)
    with pytest.raises(ValueError, match="speed"):
        cn.write_viewer(traced / "t.json", out, speed=20.0)
    with pytest.raises(TypeError, match="path or a dict"):
        cn.write_viewer(42, out)
    # An output folder that does not exist: a missing file for Python (docs/python.md, "Errors").
    with pytest.raises(FileNotFoundError, match="does not exist"):
        cn.write_viewer(traced / "t.json", traced / "no" / "v.html")
    assert out.read_text() == "old"
    assert sorted(p.name for p in traced.iterdir()) == before, "a failed call left a file behind"
