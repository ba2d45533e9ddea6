"""Type stubs of the extension module (python/src/*.cpp); docstrings live in the module."""
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

Point = Sequence[float]
Points = Union[npt.ArrayLike, Sequence[Point]]
Pose = Sequence[float]
Twist = Sequence[float]
Record = Dict[str, Any]

__version__: str

class ParseError(ValueError):
    file: str
    line: int

class NoPathError(RuntimeError):
    status: str
    result: "PlanResult"

class GridMap:
    @staticmethod
    def from_numpy(occupied: npt.ArrayLike, resolution: float = 1.0, origin: Point = (0.0, 0.0),
                   image_order: bool = False) -> "GridMap": ...
    def to_numpy(self, image_order: bool = False, dtype: str = "bool") -> np.ndarray: ...
    def occupancy_view(self) -> np.ndarray: ...
    width: int
    height: int
    shape: Tuple[int, int]
    resolution: float
    origin: Tuple[float, float]
    extent: Tuple[float, float, float, float]
    start: Optional[Tuple[int, int]]
    goal: Optional[Tuple[int, int]]
    source: str
    obstacle_ratio: float
    obstacle_count: int
    fingerprint: int
    def blocked(self, x: int, y: int) -> bool: ...
    def cell_center(self, x: int, y: int) -> Tuple[float, float]: ...
    def world_to_cell(self, x: float, y: float) -> Tuple[int, int]: ...

def load_map(path: str, unknown: str = "blocked", npy_resolution: float = 0.15, movingai_resolution: float = 1.0,
             max_cells: int = ..., max_file_bytes: int = ...) -> GridMap: ...

class DistanceField:
    values: np.ndarray
    padded: np.ndarray
    has_obstacles: bool
    data_address: int

class ObstacleInfluence:
    values: np.ndarray
    data_address: int
    truncation_radius_m: float

class ObstacleDensity:
    counts: np.ndarray
    values: np.ndarray
    scale: float
    radius_m: float
    data_address: int

def distance_field(map: GridMap) -> DistanceField: ...
def obstacle_influence(map: GridMap, truncation_radius_m: float = 0.0, method: str = "automatic",
                       scaling: str = "per_cell", outside_is_obstacle: bool = False) -> ObstacleInfluence: ...
def obstacle_density(map: GridMap, radius_m: float, method: str = "automatic",
                     outside_is_obstacle: bool = False) -> ObstacleDensity: ...

class PlanResult:
    found: bool
    status: str
    message: str
    path: np.ndarray
    grid_path: np.ndarray
    cells: np.ndarray
    start_cell: Tuple[int, int]
    goal_cell: Tuple[int, int]
    cost: float
    length_m: float
    grid_length_m: float
    expanded: int
    generated: int
    search_time_s: float
    fields_time_s: float
    metrics: Optional[Dict[str, Any]]
    smoothing: Optional[Dict[str, Any]]
    min_clearance_m: Optional[float]
    collision_rate: Optional[float]
    bottleneck: Optional[Dict[str, Any]]
    options: Dict[str, Any]
    def to_dict(self) -> Dict[str, Any]: ...

class Planner:
    def __init__(self, map: GridMap, planner: str = "improved", robot_radius_m: float = 0.0, *,
                 footprint: Optional[Point] = None, reading: str = "physical", cr_radius: Optional[float] = None,
                 sample_step: float = 0.0, **options: Any) -> None: ...
    def plan(self, start: Optional[Point] = None, goal: Optional[Point] = None, *, cells: bool = False,
             smooth: str = "none", smooth_options: Optional[Dict[str, Any]] = None, metrics: bool = True,
             check: bool = True) -> PlanResult: ...
    options: Dict[str, Any]
    map: GridMap
    fields_time_s: float

def plan(map: GridMap, start: Optional[Point] = None, goal: Optional[Point] = None, planner: str = "improved",
         robot_radius_m: float = 0.0, smooth: str = "none", *, cells: bool = False, footprint: Optional[Point] = None,
         reading: str = "physical", cr_radius: Optional[float] = None, sample_step: float = 0.0,
         smooth_options: Optional[Dict[str, Any]] = None, check: bool = True, **options: Any) -> PlanResult: ...
def compare(map: GridMap, start: Optional[Point] = None, goal: Optional[Point] = None, robot_radius_m: float = 0.0, *,
            cells: bool = False, smooth_options: Optional[Dict[str, Any]] = None, reading: str = "physical",
            cr_radius: Optional[float] = None, sample_step: float = 0.0, **options: Any) -> List[Record]: ...
def smooth(map: GridMap, path: Points, field: Optional[DistanceField] = None, **options: Any) -> Record: ...

class RobotModel:
    def __init__(self, kind: str = "mecanum", **fields: Any) -> None: ...
    kind: str
    holonomic: bool
    velocity_limits: Dict[str, float]
    accel_limits: Dict[str, float]
    wheel_speed_max: float
    footprint: Dict[str, Any]
    def inverse(self, twist: Twist) -> np.ndarray: ...
    def forward(self, wheels: Sequence[float]) -> Tuple[float, float, float]: ...
    def feasible(self, twist: Twist) -> bool: ...
    def max_wheel_speed(self, twist: Twist) -> float: ...

class MovingObstacle:
    def __init__(self, position: Point, velocity: Point = (0.0, 0.0), shape: str = "circle",
                 size: float = 0.3) -> None: ...
    position: Tuple[float, float]
    velocity: Tuple[float, float]
    shape: str
    size: float

Moving = Union[Iterable[MovingObstacle], npt.ArrayLike, None]

class DwaPlanner:
    def __init__(self, robot: RobotModel, preset: str = "improved", control_period_s: float = 0.1,
                 **options: Any) -> None: ...
    def step(self, map: GridMap, pose: Pose, velocity: Twist, target: Point, *, goal: Optional[Point] = None,
             path: Optional[Points] = None, path_hint_s: float = -1.0, moving: Moving = None,
             field: Optional[DistanceField] = None) -> Record: ...

class Scenario:
    @staticmethod
    def load(path: str, shared_data_dir: str = "", *, realism: Optional[str] = None,
             settings: Optional[Sequence[str]] = None) -> "Scenario": ...
    name: str
    description: str
    source: str
    map_source: str
    known: GridMap
    def truth(self) -> GridMap: ...
    unknown_cells: np.ndarray
    moving_count: int
    robot: RobotModel
    start: Tuple[float, float, float]
    goal: Tuple[float, float, float]
    goal_heading: bool
    seed: int
    preset: str
    variants: List[str]
    realism: str
    control_period_s: float
    time_limit_s: float
    sensor_range_m: float
    goal_tolerance_m: float

def run_episode(scenario: Scenario, preset: Optional[str] = None, seed: Optional[int] = None, *, trace: bool = True,
                max_candidates: int = 0, pose_stride: int = 4, realism: Optional[str] = None,
                **realism_options: Any) -> Record: ...

class FusedController:
    def __init__(self, robot: RobotModel, known_map: GridMap, goal: Pose, preset: str = "improved",
                 control_period_s: float = 0.1, *, tolerance_m: float = 0.3, heading: bool = False,
                 heading_tolerance_rad: float = ..., dwa_factor: int = 0) -> None: ...
    @staticmethod
    def from_scenario(scenario: Scenario, preset: Optional[str] = None) -> "FusedController": ...
    def start(self, t: float, pose: Pose, obstacle_cells: Optional[npt.ArrayLike] = None) -> bool: ...
    def step(self, t: float, pose: Pose, twist: Twist, obstacle_cells: Optional[npt.ArrayLike] = None,
             moving: Moving = None) -> Record: ...
    def goal_reached(self, pose: Pose) -> bool: ...
    plan: Record
    key_index: int
    inflation_radius_m: float

def accelerate_toward(robot: RobotModel, current: Twist, command: Twist, dt: float) -> Tuple[float, float, float]: ...
def integrate_twist(pose: Pose, twist: Twist, dt: float) -> Tuple[float, float, float]: ...
def _sweep(sizes: Optional[Sequence[int]] = None, densities: Optional[Sequence[float]] = None,
           maps_per_cell: Optional[int] = None, seed: int = 1, planners: Optional[Sequence[str]] = None,
           scenarios: Optional[Sequence[Union[str, Scenario]]] = None, episodes_per_scenario: Optional[int] = None,
           threads: int = 0, quick: bool = False, **options: Any) -> Dict[str, Any]: ...
def _set_record_type(type: Any) -> None: ...
def _write_viewer(trace_path: Optional[str], trace_json: Optional[str], out_path: str, title: str = "",
                  step: int = 0, speed: float = 1.0, autoplay: bool = False) -> None: ...
