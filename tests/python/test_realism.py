"""Episodes under a realism level (docs/python.md, "Realism"): run_episode(realism=...)
and Scenario.load(realism=..., settings=...) run what `chargenav simulate --realism`
runs; the same seed gives the same episode; a realistic episode is not the ideal one;
bad levels, values and keywords raise the documented exceptions."""
import json
import subprocess

import pytest

import chargenav as cn
from conftest import CLI, DATA, SOURCE_DIR

SCEN = DATA / "scenarios" / "paper_moving.yaml"
# The result's keys that depend on the wall clock (never compared).
WALL_CLOCK = {"cycle_time_mean_s", "cycle_time_max_s", "dwa_time_mean_s", "initial_plan_time_s", "wall_time_s",
              "realtime_factor"}


def figures(rec):
    return {k: v for k, v in rec.result.items() if k not in WALL_CLOCK}


@pytest.fixture(scope="module")
def scenario():
    return cn.Scenario.load(str(SCEN))


@pytest.fixture(scope="module")
def realistic(scenario):
    return cn.run_episode(scenario, "improved", 3, trace=False, realism="realistic")


def test_realistic_episode_runs_is_deterministic_and_differs_from_ideal(scenario, realistic):
    assert scenario.realism == "ideal"
    assert realistic.realism == "realistic" and realistic.outcome in {"goal", "collision", "timeout", "stuck"}
    assert realistic.result["cycles"] > 0
    # The lidar's perception: the cells the scans marked, and tracks of the moving obstacles.
    assert realistic.result["revealed_cells"] > 0 and realistic.result["track_velocity_samples"] > 0
    again = cn.run_episode(scenario, "improved", 3, trace=False, realism="realistic")
    assert figures(again) == figures(realistic)
    ideal = cn.run_episode(scenario, "improved", 3, trace=False)
    assert ideal.realism == "ideal" and ideal.result["track_velocity_samples"] == 0
    assert figures(ideal) == figures(cn.run_episode(scenario, "improved", 3, trace=False, realism="ideal"))
    assert figures(realistic) != figures(ideal)
    other_seed = cn.run_episode(scenario, "improved", 4, trace=False, realism="realistic")
    assert figures(other_seed) != figures(realistic)


def test_realistic_equals_simulate_and_scenario_load(scenario, realistic):
    # NB: simulate exits 0 only for a success (docs/cli.md, exit codes); the JSON either way.
    out = subprocess.run([CLI, "simulate", str(SCEN), "--preset", "improved", "--seed", "3", "--realism", "realistic",
                          "--json"], capture_output=True, text=True, cwd=SOURCE_DIR)
    assert out.returncode == (0 if realistic.success else 3), out.stderr
    p = json.loads(out.stdout.strip().splitlines()[-1])
    for k in ("outcome", "cycles", "travel_length_m", "travel_time_s", "collisions", "replans", "revealed_cells"):
        assert realistic.result[k] == p[k], k
    loaded = cn.Scenario.load(str(SCEN), realism="realistic")
    assert loaded.realism == "realistic"
    assert figures(cn.run_episode(loaded, "improved", 3, trace=False)) == figures(realistic)


def test_realism_options_override_the_level(scenario, realistic):
    # As --realism realistic --set realism.latency_cycles=0: the level, then the field.
    kw = cn.run_episode(scenario, "improved", 3, trace=False, realism="realistic", latency_cycles=0, lidar_beams=180)
    assert figures(kw) != figures(realistic)
    loaded = cn.Scenario.load(str(SCEN), realism="realistic",
                              settings=["realism.latency_cycles=0", "realism.lidar.beams=180"])
    assert figures(cn.run_episode(loaded, "improved", 3, trace=False)) == figures(kw)
    # Without a level, the keywords go on top of the scenario's (ideal) realism.
    noisy = cn.run_episode(scenario, "improved", 3, trace=False, pose_noise_m=0.05)
    assert noisy.realism == "ideal" and figures(noisy) != figures(cn.run_episode(scenario, "improved", 3, trace=False))


def test_bad_realism_raises(scenario):
    with pytest.raises(ValueError, match=r"realism\.level: expected one of ideal, realistic, harsh, got 'perfect'"):
        cn.run_episode(scenario, trace=False, realism="perfect")
    with pytest.raises(ValueError, match=r"realism\.lidar\.beams"):
        cn.run_episode(scenario, trace=False, realism="realistic", lidar_beams=0)
    with pytest.raises(ValueError, match=r"realism\.pose_noise_m"):
        cn.run_episode(scenario, trace=False, pose_noise_m=-1.0)
    with pytest.raises(TypeError, match="lidar_bemas"):
        cn.run_episode(scenario, trace=False, realism="realistic", lidar_bemas=180)
    with pytest.raises(TypeError, match="realism"):
        cn.run_episode(scenario, trace=False, realism=2)
    with pytest.raises(cn.ParseError, match="realism.level"):
        cn.Scenario.load(str(SCEN), realism="perfect")
