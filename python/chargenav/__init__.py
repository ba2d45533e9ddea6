"""chargenav: path planning and driving for a Mecanum charging robot (Zhu & Chen 2025).

The improved A* (SPEC Eq. 3-8), segmented Bezier smoothing, the improved DWA and their
fusion, from the C++ library, with numpy arrays in and out (docs/python.md):

    import chargenav as cn
    m = cn.load_map("data/third_party/ros/depot.yaml")  # from the repository root
    r = cn.plan(m, (2, 2), (28, 13), robot_radius_m=0.35, smooth="bezier")
    r.path            # (N, 2) float64, world metres
    r.metrics         # the keys `chargenav plan --json` prints

Errors: ValueError for bad input (the library's message naming the field),
FileNotFoundError for a missing file, chargenav.ParseError (a ValueError) for a file that
cannot be parsed, chargenav.NoPathError when the goal cannot be reached. Long calls
(plan, fields, smoothing, run_episode, sweep) release the GIL, so threads run in parallel.
"""
# NB: the standard modules and typing names under private aliases, so that dir(chargenav)
# shows the package's API and nothing else (__all__ lists it).
import csv as _csv
import io as _io
import json as _json
import os as _os
from typing import Any as _Any, Dict as _Dict, Iterable as _Iterable, List as _List, Optional as _Optional
from typing import Sequence as _Sequence, Union as _Union

from . import _chargenav
from ._chargenav import (  # noqa: F401  (re-exported API)
    DistanceField,
    DwaPlanner,
    FusedController,
    GridMap,
    MovingObstacle,
    NoPathError,
    ObstacleDensity,
    ObstacleInfluence,
    ParseError,
    Planner,
    PlanResult,
    RobotModel,
    Scenario,
    accelerate_toward,
    compare,
    distance_field,
    integrate_twist,
    load_map,
    obstacle_density,
    obstacle_influence,
    plan,
    run_episode,
    smooth,
)

__version__ = _chargenav.__version__

__all__ = [
    "DistanceField", "DiffDrive", "DwaPlanner", "FusedController", "GridMap", "Mecanum", "MovingObstacle",
    "NoPathError", "ObstacleDensity", "ObstacleInfluence", "ParseError", "Planner", "PlanResult", "Record",
    "RobotModel", "Scenario", "accelerate_toward", "compare", "distance_field", "dwa_step", "integrate_twist",
    "load_map", "obstacle_density", "obstacle_influence", "plan", "run_episode", "smooth", "sweep", "write_viewer",
]


class Record(dict):
    """A result: a dict whose keys are also attributes (``r.command`` is ``r["command"]``).

    Arrays are numpy arrays; ``repr`` shows scalars and the arrays' shapes.
    """

    __slots__ = ()

    def __getattr__(self, name: str) -> _Any:
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    def __dir__(self) -> _List[str]:
        return sorted(set(super().__dir__()) | set(self.keys()))

    def __repr__(self) -> str:
        parts = []
        for k, v in self.items():
            shape = getattr(v, "shape", None)
            if shape is not None:
                parts.append(f"{k}=array({getattr(v, 'dtype', '')}, {tuple(shape)})")
            elif isinstance(v, (list, tuple)) and len(v) > 4:
                parts.append(f"{k}={type(v).__name__}({len(v)} items)")
            elif isinstance(v, dict) and len(v) > 4:
                parts.append(f"{k}=dict({len(v)} keys)")
            else:
                parts.append(f"{k}={v!r}")
        return "Record(" + ", ".join(parts) + ")"


_chargenav._set_record_type(Record)


class Mecanum(RobotModel):
    """The project's reference four-wheel Mecanum base (docs/robot.md) with the given
    fields changed: r = 0.076 m, lx = 0.30 m, ly = 0.25 m, w_max = 15 rad/s,
    vx in [-0.5, 1.0] m/s, |vy| <= 0.6 m/s, |wz| <= 1.5 rad/s, a = (1, 1, 2), a 0.45 m disc.

    Keywords: the declared robot options (docs/scenarios.md, robot.*) with '_' for '.'
    (velocity_vx_max, accel_ax, footprint_radius_m, mecanum_wheel_radius_m, ...), or the
    shorter wheel_radius_m, half_length_m, half_width_m, vx_min, vx_max, vy_max, wz_max,
    ax, ay, awz, covering_circles, covering_rows; footprint=(length, width) for a rectangle. TypeError
    for any other keyword, ValueError for an invalid robot (the library's message).
    """

    def __init__(self, **fields: _Any) -> None:
        super().__init__("mecanum", **fields)


class DiffDrive(RobotModel):
    """The differential-drive counterpart (docs/robot.md): r = 0.10 m, b = 0.25 m,
    w_max = 12 rad/s, vx in [0, 1.0] m/s, vy = 0, |wz| <= 1.5 rad/s, same accelerations and
    footprint. Keywords as Mecanum, with half_track_m instead of half_length_m/half_width_m.
    """

    def __init__(self, **fields: _Any) -> None:
        super().__init__("differential", **fields)


def dwa_step(robot: RobotModel, map: GridMap, pose: _Sequence[float], velocity: _Sequence[float],
             target: _Sequence[float], preset: str = "improved", *, goal: _Optional[_Sequence[float]] = None,
             path: _Any = None, moving: _Optional[_Iterable[MovingObstacle]] = None,
             field: _Optional[DistanceField] = None, **options: _Any) -> Record:
    """One DWA cycle with a hand-made context: DwaPlanner(robot, preset, **options).step(...)."""
    return DwaPlanner(robot, preset, **options).step(map, pose, velocity, target, goal=goal, path=path,
                                                     moving=moving, field=field)


def _value(text: str) -> _Any:
    """A CSV cell as the number it writes (integers exactly), else the text."""
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def _rows(text: str) -> _List[_Dict[str, _Any]]:
    return [{k: _value(v) for k, v in row.items()} for row in _csv.DictReader(_io.StringIO(text))]


def sweep(*args: _Any, **kwargs: _Any) -> Record:
    r = _chargenav._sweep(*args, **kwargs)
    out = Record()
    for table in ("maps", "summary", "paired", "episodes", "episode_summary"):
        out[table] = _rows(r[table + "_csv"])
    out.update(r)
    return out


sweep.__doc__ = _chargenav._sweep.__doc__


def write_viewer(trace: _Union[str, "_os.PathLike[str]", _Dict[str, _Any]], out_path: _Union[str, "_os.PathLike[str]"],
                 *, title: str = "", step: int = 0, speed: float = 1.0, autoplay: bool = False) -> None:
    """Writes the self-contained HTML replay viewer of one episode (docs/viewer.md), as
    ``chargenav viewer TRACE.json OUT.html`` does.

    trace: the path of a JSON trace (what ``chargenav simulate --trace FILE`` writes), or
    that trace parsed (a dict, e.g. ``json.load``). out_path: the HTML file, replaced
    atomically. title, step, speed (0.25 .. 8), autoplay: how the page opens.

    Raises FileNotFoundError for a missing trace file, chargenav.ParseError (a ValueError)
    for a file that is not JSON (``line``: where) or lacks what the viewer needs (the
    message names the key, e.g. ``trace.steps[2].pose``), ValueError for such a dict or a
    bad option, TypeError for another kind of ``trace``. Nothing is written on an error.
    """
    if isinstance(trace, (str, _os.PathLike)):
        _chargenav._write_viewer(_os.fspath(trace), None, _os.fspath(out_path), title, step, speed, autoplay)
    elif isinstance(trace, dict):
        try:
            text = _json.dumps(trace, allow_nan=False)
        except ValueError as e:  # NaN or infinity: not JSON
            raise ValueError(f"write_viewer: the trace is not JSON: {e}") from None
        _chargenav._write_viewer(None, text, _os.fspath(out_path), title, step, speed, autoplay)
    else:
        raise TypeError(f"write_viewer: trace must be a path or a dict (a parsed trace), got {type(trace).__name__}")
