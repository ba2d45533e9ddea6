"""plan(), Planner, compare() and smooth() against the C++ library's own output (the
CLI's --json), and every error class of planning."""
import numpy as np
import pytest

import chargenav as cn
from conftest import DATA, run_cli, shared

METRIC_KEYS = ["length_m", "turning_points", "max_curvature", "smoothness", "max_tangent_jump_rad",
               "min_clearance_m", "mean_clearance_m", "min_clearance_vertices_m", "collision_rate",
               "segment_collision_rate", "collision_length_share", "corner_touches", "obstacle_cells_touched",
               "collision_free", "robot_radius_m"]


def assert_same_as_cli(r, j):
    assert j["found"] and r.found
    # Paths: the same doubles (the CLI's JSON writes round-trip exactly).
    assert np.array_equal(r.path, np.array(j["path"]))
    assert np.array_equal(r.grid_path, np.array(j["grid_path"]))
    assert np.array_equal(r.cells, np.array(j["cells"]))
    d = r.to_dict()
    for k in METRIC_KEYS + ["cost", "expanded", "generated", "grid_min_cell_centre_distance_m", "start_cell", "goal_cell",
                            "status"]:
        want = tuple(j[k]) if isinstance(j[k], list) else j[k]
        assert d[k] == want, k
    if "smoothing" in j:
        for k, v in j["smoothing"].items():
            # NB: the CLI's verdict on its exit code is not a property of the smoothing.
            if k not in ("time_s", "meets_curvature_limit", "curvature_violation_accepted"):
                assert r.smoothing[k] == v, k
        # One clearance convention: beyond R, the centre distance R more.
        s = r.smoothing
        assert s["min_clearance_m"] == pytest.approx(s["min_centre_distance_m"] - s["robot_radius_m"], abs=1e-12)
    if "footprint_min_clearance_m" in j:
        assert d["footprint_min_clearance_m"] == j["footprint_min_clearance_m"]
        # r.metrics has it too (issue 23: only to_dict() had it).
        assert r.metrics["footprint_min_clearance_m"] == j["footprint_min_clearance_m"]
    for k, v in j["options"].items():
        if k != "improved":
            assert r.options[k] == v, k


@pytest.mark.parametrize("planner", ["traditional", "improved", "dijkstra", "reference8", "jps"])
def test_plan_equals_cli_on_paper_map(paper20, planner):
    map_path = DATA / "maps" / "paper_20x20.txt"
    j = run_cli("plan", map_path, "--planner", planner, "--json")
    r = cn.plan(paper20, planner=planner)
    assert_same_as_cli(r, j)
    assert r.path.shape == (len(j["path"]), 2) and r.path.dtype == np.float64


def test_plan_equals_cli_on_ros_map_with_robot_and_smoothing(depot):
    j = run_cli("plan", shared("ros", "depot.yaml"), "--start", "2,2", "--goal", "28,13", "--robot-radius-m", "0.35",
                "--smooth", "bezier", "--json")
    r = cn.plan(depot, (2, 2), (28, 13), robot_radius_m=0.35, smooth="bezier")
    assert_same_as_cli(r, j)
    assert r.smoothing["status"] == "ok" and len(r.path) > len(r.grid_path)


def test_plan_options_and_footprint_equal_cli(depot, paper20):
    j = run_cli("plan", shared("ros", "depot.yaml"), "--start", "2,2", "--goal", "28,13", "--footprint", "0.6,0.5",
                "--planner", "traditional", "--heuristic", "octile", "--corner-rule", "need_both", "--json")
    r = cn.plan(depot, (2, 2), (28, 13), planner="traditional", footprint=(0.6, 0.5), heuristic="octile",
                corner_rule="need_both")
    assert_same_as_cli(r, j)
    j = run_cli("plan", DATA / "maps" / "paper_20x20.txt", "--reading", "paper", "--w1-max", "1.5",
                "--density-radius-m", "3", "--cells", "--start", "0,0", "--goal", "19,19", "--json")
    r = cn.plan(paper20, (0, 0), (19, 19), cells=True, reading="paper", w1_max=1.5, density_radius_m=3.0)
    assert_same_as_cli(r, j)


def test_planner_repeated_queries_equal_one_shot(paper20):
    p = cn.Planner(paper20, "improved")
    a = p.plan()
    b = p.plan()
    c = cn.plan(paper20)
    assert np.array_equal(a.path, b.path) and np.array_equal(a.path, c.path) and a.cost == c.cost
    n = p.plan(metrics=False)
    assert n.metrics is None and np.array_equal(n.path, a.path)
    assert "Planner(improved" in repr(p) and "PlanResult(improved" in repr(a)


def test_compare_equals_cli(paper20):
    j = run_cli("compare", DATA / "maps" / "paper_20x20.txt", "--json")
    rows = cn.compare(paper20)
    assert [r.planner for r in rows] == [r["planner"] for r in j["rows"]]
    for mine, ref in zip(rows, j["rows"]):
        assert np.array_equal(mine.path, np.array(ref["path"])), mine.planner
        for k in METRIC_KEYS + ["expanded"]:
            assert mine[k] == ref[k], (mine.planner, k)


def test_compare_for_a_robot_equals_cli(depot):
    # The metric policy with a planning disc: clearance for 0.3 m, collisions for it too.
    j = run_cli("compare", shared("ros", "depot.yaml"), "--start", "2,2", "--goal", "28,13",
                "--robot-radius-m", "0.3", "--json")
    rows = cn.compare(depot, (2, 2), (28, 13), robot_radius_m=0.3)
    assert [r.planner for r in rows] == [r["planner"] for r in j["rows"]]
    for mine, ref in zip(rows, j["rows"]):
        assert mine.found == ref["found"], mine.planner
        if not ref["found"]:
            continue
        assert np.array_equal(mine.path, np.array(ref["path"])), mine.planner
        for k in METRIC_KEYS + ["expanded"]:
            assert mine[k] == ref[k], (mine.planner, k)


def test_smooth_any_polyline(depot):
    r = cn.plan(depot, (2, 2), (28, 13), robot_radius_m=0.35)
    field = cn.distance_field(depot)
    opts = dict(robot_radius_m=0.35, outside="blocked")
    s = cn.smooth(depot, r.grid_path, field, **opts)
    s2 = cn.smooth(depot, r.grid_path.tolist(), **opts)  # a list works, the field is computed
    ref = cn.plan(depot, (2, 2), (28, 13), robot_radius_m=0.35, smooth="bezier")
    assert np.array_equal(s.path, ref.path) and np.array_equal(s2.path, s.path)
    assert s["status"] == "ok" and s["max_curvature"] <= s["kappa_max"] + 1e-9
    # A hand-made polyline on the paper map: an L with a right angle gets a fillet.
    m = cn.GridMap.from_numpy(np.zeros((10, 10), bool))
    l = cn.smooth(m, [(0.5, 0.5), (5.5, 0.5), (5.5, 5.5)], robot_radius_m=0.0)
    assert l["status"] == "ok" and l["length_m"] < 10.0 and l["path"].shape[1] == 2
    with pytest.raises(ValueError, match="min_turning_radius"):
        cn.smooth(m, [(0.5, 0.5), (5.5, 0.5)], min_turning_radius_m=-1.0)
    with pytest.raises(ValueError, match=r"\(N, 2\)"):
        cn.smooth(m, np.zeros((4, 3)))
    with pytest.raises(TypeError, match="radius_m"):
        cn.smooth(m, [(0.5, 0.5), (5.5, 0.5)], radius_m=1.0)


def test_no_path_error(depot):
    occ = np.zeros((10, 10), bool)
    occ[:, 5] = True  # a wall from bottom to top
    m = cn.GridMap.from_numpy(occ)
    with pytest.raises(cn.NoPathError) as e:
        cn.plan(m, (1.5, 1.5), (8.5, 8.5))
    assert e.value.status == "no_path" and not e.value.result.found and "no path" in str(e.value)
    r = cn.plan(m, (1.5, 1.5), (8.5, 8.5), check=False)
    assert not r.found and r.message and r.path.shape == (0, 2)
    with pytest.raises(cn.NoPathError) as e:
        cn.plan(m, (1.5, 1.5), (8.5, 8.5), planner="traditional", max_expansions=3)
    assert e.value.status == "max_expansions"
    # A robot too wide for a door: the bottleneck is reported.
    occ = np.zeros((20, 40), bool)
    occ[:, 20] = True
    occ[9:11, 20] = False  # a 2-cell door
    m = cn.GridMap.from_numpy(occ, resolution=0.1)
    with pytest.raises(cn.NoPathError) as e:
        cn.plan(m, (0.5, 1.0), (3.5, 1.0), robot_radius_m=0.3)
    b = e.value.result.bottleneck
    assert b is not None and b["width_m"] < 0.6


def test_plan_errors(paper20):
    j = run_cli("plan", DATA / "maps" / "paper_20x20.txt", "--start", "50,50", expect=2)
    assert j is None
    with pytest.raises(ValueError, match="off the map"):
        cn.plan(paper20, (50, 50))
    blocked = tuple(int(v) for v in np.argwhere(paper20.to_numpy())[0][::-1])
    with pytest.raises(ValueError, match=r"= cell \(%d, %d\) is occupied" % blocked):
        cn.plan(paper20, blocked, cells=True)
    # A NaN start is not a number, not "off the map" (issue 23).
    with pytest.raises(ValueError, match=r"start \(.*\) is not a finite number"):
        cn.plan(paper20, (float("nan"), 1.0))
    with pytest.raises(ValueError, match="heuristic_weight"):
        cn.plan(paper20, heuristic_weight=-1.0)
    with pytest.raises(ValueError, match="planner"):
        cn.plan(paper20, planner="best")
    with pytest.raises(ValueError, match="heuristic"):
        cn.plan(paper20, heuristic="straight")
    with pytest.raises(ValueError, match="robot_radius"):
        cn.plan(paper20, robot_radius_m=float("nan"))
    with pytest.raises(ValueError, match="both"):
        cn.plan(paper20, robot_radius_m=0.3, footprint=(0.6, 0.5))
    with pytest.raises(ValueError, match="smooth"):
        cn.plan(paper20, smooth="spline")
    with pytest.raises(TypeError, match="max_expansions"):
        cn.plan(paper20, max_expansions=-1)
    with pytest.raises(TypeError, match="heuristic_weight"):
        cn.plan(paper20, heuristic_weight="heavy")
    with pytest.raises(TypeError, match="w3_min"):
        cn.plan(paper20, w3_min=1.0)
    with pytest.raises(ValueError, match="pair"):
        cn.plan(paper20, start=(1, 2, 3, 4))
    m = cn.GridMap.from_numpy(np.zeros((5, 5), bool))
    with pytest.raises(ValueError, match="no start"):
        cn.plan(m)


def test_given_turning_radius_holds_on_fine_grids(depot):
    # Issue 23: smooth_options={'min_turning_radius_m': 2.0} is not replaced by the
    # fine-grid default (0.25 m) on a 0.05 m SLAM map; both given: the fine-grid one.
    d = cn.plan(depot, (2, 2), (28, 13), robot_radius_m=0.3, smooth="bezier")
    assert d.smoothing["kappa_max"] == 4.0 and d.smoothing["fine_grid"]
    r = cn.plan(depot, (2, 2), (28, 13), robot_radius_m=0.3, smooth="bezier",
                smooth_options={"min_turning_radius_m": 2.0})
    assert r.smoothing["kappa_max"] == 0.5 and r.smoothing["min_turning_radius_m"] == 2.0
    b = cn.plan(depot, (2, 2), (28, 13), robot_radius_m=0.3, smooth="bezier",
                smooth_options={"min_turning_radius_m": 2.0, "fine_grid_min_turning_radius_m": 0.3})
    assert b.smoothing["min_turning_radius_m"] == pytest.approx(0.3)
