"""sweep() against `chargenav sweep` (the same rows), and thread-count independence."""
import csv
import io

import pytest

import chargenav as cn
from conftest import DATA, run_cli

TIMINGS = {"search_time_s", "smooth_time_s", "wall_time_s"}


def rows_without_timings(text):
    return [{k: v for k, v in r.items() if k not in TIMINGS} for r in csv.DictReader(io.StringIO(text))]


def test_sweep_equals_cli(tmp_path):
    run_cli("sweep", "--out", tmp_path, "--sizes", "10,16", "--densities", "0.1,0.3", "--maps", "2", "--seed", "7",
            "--threads", "2", "--planners", "traditional,improved,bezier", "--no-png", "--no-svg", "--quiet", parse=False)
    r = cn.sweep(sizes=[10, 16], densities=[0.1, 0.3], maps_per_cell=2, seed=7, threads=2,
                 planners=["traditional", "improved", "bezier"])
    assert rows_without_timings(r.maps_csv) == rows_without_timings((tmp_path / "sweep_maps.csv").read_text())
    assert len(r.maps) == 2 * 2 * 2 * 3 and len(r.summary) == 2 * 2 * 3
    # The dict rows are the CSV's rows, typed.
    for row, c in zip(r.maps, csv.DictReader(io.StringIO(r.maps_csv))):
        assert row["planner"] == c["planner"] and row["expanded"] == int(c["expanded"])
        assert row["length_m"] == float(c["length_m"]) and isinstance(row["map_seed"], int)
    s = r.summary[0]
    assert s["found"] <= s["maps"] and s["length_m_lo"] <= s["length_m_mean"] <= s["length_m_hi"]
    assert {p["a"] for p in r.paired} <= {"improved", "bezier"}
    # The summary too, but for the timing columns (search_time_s_mean, ...).
    no_time = lambda text: [{k: v for k, v in row.items() if not k.startswith(("search_time_s", "d_search_time_s"))}
                            for row in csv.DictReader(io.StringIO(text))]
    assert no_time(r.summary_csv) == no_time((tmp_path / "sweep_summary.csv").read_text())
    assert no_time(r.paired_csv) == no_time((tmp_path / "sweep_paired.csv").read_text())


def test_sweep_with_episodes_is_thread_independent():
    kw = dict(sizes=[10], densities=[0.2], maps_per_cell=2, seed=3, planners=["traditional"],
              scenarios=[str(DATA / "scenarios" / "paper_moving.yaml")], episodes_per_scenario=1)
    one, two = cn.sweep(threads=1, **kw), cn.sweep(threads=2, **kw)
    strip = lambda rows: [{k: v for k, v in r.items() if k not in TIMINGS} for r in rows]
    assert strip(one.maps) == strip(two.maps) and strip(one.episodes) == strip(two.episodes)
    assert [e["preset"] for e in one.episodes] == ["traditional", "improved"]
    with pytest.raises(ValueError, match="densit"):
        cn.sweep(densities=[1.5], maps_per_cell=1)
    with pytest.raises(ValueError, match="planner"):
        cn.sweep(planners=["magic"])
    with pytest.raises(TypeError, match="maps"):
        cn.sweep(maps=3)
