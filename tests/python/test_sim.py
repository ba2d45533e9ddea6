"""Robots, one DWA step, scenarios, episodes (against `chargenav simulate`) and the
FusedController step by step (replaying a C++ episode's trace gives its commands)."""
import json
import math

import numpy as np
import pytest

import chargenav as cn
from conftest import DATA, run_cli

SCEN = DATA / "scenarios" / "paper_moving.yaml"
UNKNOWN = DATA / "scenarios" / "paper_unknown.yaml"
WALL_CLOCK = {"cycle_time_mean_s", "cycle_time_max_s", "dwa_time_mean_s", "initial_plan_time_s", "wall_time_s",
              "realtime_factor"}


def test_robot_models_kinematics():
    mec, diff = cn.Mecanum(), cn.DiffDrive()
    assert mec.kind == "mecanum" and mec.holonomic and not diff.holonomic
    assert isinstance(mec, cn.RobotModel) and "Mecanum(" in repr(mec) and "DiffDrive(" in repr(diff)
    rng = np.random.default_rng(3)
    for _ in range(20):
        t = tuple(rng.uniform(-0.5, 0.5, 3))
        w = mec.inverse(t)
        assert w.shape == (4,) and np.allclose(mec.forward(w), t, atol=1e-12)
        wd = diff.inverse((t[0], 0.0, t[2]))
        assert wd.shape == (2,) and np.allclose(diff.forward(wd), (t[0], 0.0, t[2]), atol=1e-12)
    # SPEC section 3: w1 = (vx - vy - l wz) / r, l = lx + ly.
    r, l = 0.076, 0.30 + 0.25
    assert mec.inverse((0.3, 0.1, 0.2))[0] == pytest.approx((0.3 - 0.1 - l * 0.2) / r)
    assert mec.feasible((0.5, 0.3, 0.0)) and not mec.feasible((2.0, 0.0, 0.0))
    big = cn.Mecanum(vx_max=2.0, wheel_speed_max=40.0, footprint=(0.7, 0.5))
    assert big.feasible((1.5, 0.0, 0.0)) and big.footprint["shape"] == "rectangle"
    with pytest.raises(ValueError, match="vx"):
        cn.Mecanum(vx_min=1.0, vx_max=0.5)
    with pytest.raises(TypeError, match="half_track_m"):
        cn.Mecanum(half_track_m=0.3)
    with pytest.raises(ValueError, match="4 wheel"):
        mec.forward([1.0, 2.0])


def dwa_room():
    """The room of examples/dwa_step.cpp: 10 x 6 m at 0.05 m, a 1 m box at (4..5, 2.5..3.5)."""
    occ = np.zeros((120, 200), bool)
    occ[50:70, 80:100] = True
    return cn.GridMap.from_numpy(occ, resolution=0.05)


def test_dwa_step_with_hand_made_context():
    m = dwa_room()
    field = cn.distance_field(m)
    dwa = cn.DwaPlanner(cn.Mecanum(), "improved")
    r = dwa.step(m, (2.0, 3.0, 0.0), (0.3, 0.0, 0.0), (8.0, 3.0), field=field)
    assert r.status == "ok" and r.chosen >= 0
    k = len(r.total)
    assert r.twists.shape == (k, 3) and r.raw.shape == (k, 5) and r.normalised.shape == (k, 5)
    assert r.poses.shape[0] == k and r.poses.shape[2] == 3 and r.critics[:3] == ["head", "dist", "vel"]
    assert r.command == tuple(r.twists[r.chosen])
    # The chosen sample is the best admissible one (ties: the lowest index).
    best = np.flatnonzero(r.admissible)[np.argmax(r.total[r.admissible])]
    assert r.chosen == best
    assert np.allclose(r.poses[:, 0, :], (2.0, 3.0, 0.0))  # every rollout starts at the pose
    again = cn.dwa_step(cn.Mecanum(), m, (2.0, 3.0, 0.0), (0.3, 0.0, 0.0), (8.0, 3.0))  # field computed
    assert again.command == r.command and np.array_equal(again.total, r.total)
    # A moving obstacle right ahead changes the choice; an array and objects are the same.
    mv = cn.MovingObstacle((2.8, 3.0), (-0.5, 0.0), size=0.3)
    a = dwa.step(m, (2.0, 3.0, 0.0), (0.3, 0.0, 0.0), (8.0, 3.0), field=field, moving=[mv])
    b = dwa.step(m, (2.0, 3.0, 0.0), (0.3, 0.0, 0.0), (8.0, 3.0), field=field,
                 moving=np.array([[2.8, 3.0, -0.5, 0.0, 0.3]]))
    assert a.command == b.command and a.command != r.command
    with pytest.raises(ValueError, match="pose"):
        dwa.step(m, (float("nan"), 3.0, 0.0), (0.0, 0.0, 0.0), (8.0, 3.0), field=field)
    with pytest.raises(ValueError, match="twist"):
        dwa.step(m, (2.0, 3.0, 0.0), (0.0, 0.0), (8.0, 3.0), field=field)
    with pytest.raises(ValueError, match="samples"):
        cn.DwaPlanner(cn.Mecanum(), vx_samples=0)


def test_dwa_and_robot_keywords_are_the_declared_names():
    """Issue 24: a keyword is a declared name with '_' for '.', the older spellings kept."""
    m = dwa_room()
    field = cn.distance_field(m)
    args = (m, (2.0, 3.0, 0.0), (0.3, 0.0, 0.0), (8.0, 3.0))
    base = cn.DwaPlanner(cn.Mecanum(), "improved").step(*args, field=field)
    new = cn.DwaPlanner(cn.Mecanum(), "improved", samples_vx=7, weights_alpha=0.4).step(*args, field=field)
    old = cn.DwaPlanner(cn.Mecanum(), "improved", vx_samples=7, alpha=0.4).step(*args, field=field)
    assert len(new.total) == len(old.total) != len(base.total)
    assert new.command == old.command and np.array_equal(new.total, old.total)
    # Names the hand-written keywords never had reach the planner too.
    only_goal = cn.DwaPlanner(cn.Mecanum(), "improved", normalisation="none",
                              escape_targets_wz=5).step(*args, field=field)
    assert only_goal.status == "ok"
    with pytest.raises(ValueError, match=r"dwa\.samples\.vx: expected an integer in 1\.\.1000, got 0"):
        cn.DwaPlanner(cn.Mecanum(), samples_vx=0)
    with pytest.raises(ValueError, match="dwa.normalisation: expected one of sum, min_max, none"):
        cn.DwaPlanner(cn.Mecanum(), normalisation="max")
    with pytest.raises(ValueError, match="both"):
        cn.DwaPlanner(cn.Mecanum(), alpha=0.1, weights_alpha=0.2)
    # Issue 24 item 5: the member path is the name, the old name its alias.
    canonical = cn.DwaPlanner(cn.Mecanum(), "improved", samples_vx=7,
                              critics_head_weight=0.4).step(*args, field=field)
    assert canonical.command == new.command and np.array_equal(canonical.total, new.total)
    with pytest.raises(ValueError, match="both"):
        cn.DwaPlanner(cn.Mecanum(), critics_head_weight=0.1, weights_alpha=0.2)
    with pytest.raises(TypeError, match="'weights_alfa'"):
        cn.DwaPlanner(cn.Mecanum(), weights_alfa=0.1)
    # The robot: declared names, the older spellings, the kind's own wheels.
    a, b = cn.Mecanum(velocity_vx_max=0.8, accel_ax=0.5), cn.Mecanum(vx_max=0.8, ax=0.5)
    assert repr(a) == repr(b) and repr(a) != repr(cn.Mecanum())
    turn = (0.3, 0.0, 0.5)
    d = cn.DiffDrive(half_track_m=0.3).inverse(turn)
    assert np.array_equal(d, cn.DiffDrive(diff_half_track_m=0.3).inverse(turn))
    assert not np.array_equal(d, cn.DiffDrive().inverse(turn))
    with pytest.raises(ValueError, match="robot.velocity.vy_max: expected a non-negative number, got -1"):
        cn.Mecanum(velocity_vy_max=-1.0)
    with pytest.raises(TypeError, match="'vx_maximum'"):
        cn.Mecanum(vx_maximum=1.0)


def test_scenario_load_and_errors(tmp_path):
    sc = cn.Scenario.load(str(SCEN))
    assert sc.name == "paper_moving" and sc.moving_count == 4 and sc.seed == 3
    assert sc.known.shape == (22, 22) and "Scenario('paper_moving'" in repr(sc)
    with pytest.raises(FileNotFoundError):
        cn.Scenario.load(str(tmp_path / "none.yaml"))
    bad = tmp_path / "bad.yaml"
    text = SCEN.read_text().replace("map: maps/", f"map: {SCEN.parent}/maps/")
    bad.write_text(text.replace("time_limit_s: 150", "time_limit_s: -3"))
    with pytest.raises(cn.ParseError) as e:
        cn.Scenario.load(str(bad))
    assert "time_limit_s" in str(e.value) and e.value.line > 0


@pytest.mark.parametrize("preset,seed", [("improved", 3), ("traditional", 3), ("improved", 5),
                                         ("improved_no_prediction", 4)])
def test_episode_equals_cli(preset, seed, tmp_path):
    trace_file = tmp_path / "trace.json"
    j = run_cli("simulate", SCEN, "--preset", preset, "--seed", seed, "--json", "--trace", trace_file)
    e = cn.run_episode(cn.Scenario.load(str(SCEN)), preset, seed)
    for k, v in e.result.items():
        if k not in WALL_CLOCK:
            assert j[k] == v, k
    assert e.outcome == j["outcome"] and e.success == j["success"]
    # The trace arrays are the C++ trace (the JSON file rounds to 4 decimals).
    t = json.loads(trace_file.read_text())
    steps = t["steps"]
    assert len(e.t) == len(steps) == e.result["cycles"]
    assert np.allclose(e.poses, [s["pose"] for s in steps], atol=1e-4)
    assert np.allclose(e.commands, [s["command"] for s in steps], atol=1e-4)
    assert e.obstacles.positions.shape == (len(steps), 4, 2)
    assert [ev["type"] for ev in e.events] == [ev["type"] for ev in t["events"]]
    assert len(e.plans) == len(t["global_paths"]) and e.plans[0].found


def test_scenario_variants_by_name():
    """The preset keyword takes any of the scenario's variants (docs/scenarios.md,
    "Variants"); an unknown one is a ValueError listing them."""
    sc = cn.Scenario.load(str(SCEN))
    assert sc.variants == ["traditional", "improved", "improved_no_prediction"] and sc.preset == "improved"
    e = cn.run_episode(sc, "improved_no_prediction", 4, trace=False)
    assert e.preset == "improved_no_prediction" and e.result["preset"] == "improved_no_prediction"
    with pytest.raises(ValueError, match="unknown variant 'fastest': the scenario has traditional, improved, "
                                         "improved_no_prediction"):
        cn.run_episode(sc, "fastest", trace=False)
    with pytest.raises(ValueError, match="unknown variant"):
        cn.FusedController.from_scenario(sc, "fastest")
    assert "FusedController(improved" in repr(cn.FusedController.from_scenario(sc, "improved_no_prediction"))


def test_fused_controller_replays_the_episode():
    """Fed the poses, twists and perceptions of a C++ episode, the controller gives the
    commands the episode applied (the simulator is a World + this controller + physics)."""
    sc = cn.Scenario.load(str(UNKNOWN))
    e = cn.run_episode(sc, "improved")
    assert len(e.revealed) > 0, "the scenario must reveal unknown cells"
    ctl = cn.FusedController.from_scenario(sc, "improved")
    rev = e.revealed
    # NB: run_episode looks around once before its initial plan (not a trace step): the
    # unknown cells whose square lies within the sensor's range of the start.
    m, (x0, y0) = sc.known, sc.start[:2]
    cells = sc.unknown_cells
    lo = np.array(m.origin) + cells * m.resolution
    near = np.clip((x0, y0), lo, lo + m.resolution)
    first = cells[np.hypot(near[:, 0] - x0, near[:, 1] - y0) <= sc.sensor_range_m]
    assert ctl.start(0.0, sc.start, first)
    replans = 0
    for i in range(len(e.t)):
        cells = rev[rev[:, 0] == i][:, 1:].astype(int)
        seen = [cn.MovingObstacle(tuple(e.obstacles.positions[i, j]), tuple(e.obstacles.velocities[i, j]),
                                  str(e.obstacles.shapes[j]), float(e.obstacles.sizes[j]))
                for j in np.flatnonzero(e.obstacles.seen[i])]
        s = ctl.step(float(e.t[i]), tuple(e.poses[i]), tuple(e.twists[i]), cells, seen)
        assert s.command == tuple(e.commands[i]), f"step {i}"
        assert s.mode == e.modes[i]
        replans += s.replanned
    assert replans == e.result["replans"] and ctl.goal_reached(e.final_pose) == e.success


def test_fused_controller_in_a_python_loop():
    """examples/fused_loop.cpp in Python: a box the map lacks is seen, re-planned around."""
    occ = np.zeros((80, 120), bool)
    occ[20:60, 60] = True
    known = cn.GridMap.from_numpy(occ, 0.1)
    unseen = [(x, y) for y in range(15, 25) for x in range(85, 95)]
    robot = cn.Mecanum()
    ctl = cn.FusedController(robot, known, (11.0, 1.5, 0.0), "improved", 0.1, tolerance_m=0.2)

    def perceive(pose):
        seen = [c for c in unseen if math.hypot(0.1 * c[0] + 0.05 - pose[0], 0.1 * c[1] + 0.05 - pose[1]) <= 3.0]
        for c in seen:
            unseen.remove(c)
        return np.array(seen, dtype=int).reshape(-1, 2)

    pose, twist, t = (1.0, 1.5, 0.0), (0.0, 0.0, 0.0), 0.0
    assert ctl.start(t, pose, perceive(pose))
    replans = 0
    for _ in range(600):
        if ctl.goal_reached(pose):
            break
        s = ctl.step(t, pose, twist, perceive(pose))
        replans += s.replanned
        twist = cn.accelerate_toward(robot, twist, s.command, 0.1)
        pose = cn.integrate_twist(pose, twist, 0.1)
        t += 0.1
    assert ctl.goal_reached(pose) and replans >= 1 and not unseen
    with pytest.raises(RuntimeError):
        cn.FusedController(robot, known, (11.0, 1.5, 0.0)).step(0.0, pose, twist)
    with pytest.raises(ValueError):
        cn.FusedController(robot, known, (11.0, 1.5, 0.0), tolerance_m=-1.0)
