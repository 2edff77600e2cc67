"""Type stubs of the rearrange package (docs/python.md)."""
import enum
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
git_commit: str

class ErrorKind(enum.Enum):
    """What kind of bad input a rearrange.Error reports."""
    io: int
    parse: int
    schema: int
    non_finite: int
    unknown_name: int
    off_surface: int
    unreachable: int
    overlap: int
    missing_mesh: int
    robot: int
    mismatch: int
    invalid_argument: int

class Error(Exception):
    """Bad input: str(e) is '<file or argument>: <reason>'."""
    kind: ErrorKind
    source: str
    """The file or argument at fault."""
    reason: str
    """The reason, without the source."""

class Pose:
    """A placement: x, y, z (m) and yaw about z (rad) of an object frame."""
    def __init__(self, x: float, y: float, z: Optional[float] = None, yaw: float = 0.0) -> None: ...
    @property
    def x(self) -> float: ...
    @property
    def y(self) -> float: ...
    @property
    def z(self) -> Optional[float]:
        """None in a pose given to a Problem: the height of the support surface below."""
    @property
    def yaw(self) -> float: ...
    @property
    def matrix(self) -> npt.NDArray[np.float64]:
        """The 4x4 homogeneous transform X_WO."""

PoseLike = Union[Pose, Tuple[float, float], Tuple[float, float, Optional[float]],
                 Tuple[float, float, Optional[float], float], Mapping[str, Optional[float]]]

class Object:
    """A movable object of a problem."""
    def __init__(self, name: str, type: str, start: PoseLike, goal: PoseLike) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def type(self) -> str:
        """The object type's name in the scene."""
    @property
    def start(self) -> Pose: ...
    @property
    def goal(self) -> Pose: ...

class Problem:
    """A scene and movable objects with start and goal poses; keeps its arm environment."""
    def __init__(self, scene: str, objects: Iterable[Union[Object, Mapping[str, Any]]], *,
                 name: str = "problem", cache_dir: Optional[str] = None,
                 vertices: Optional[int] = None, precompute: bool = False) -> None: ...
    @staticmethod
    def load(path: str, *, cache_dir: Optional[str] = None, vertices: Optional[int] = None,
             precompute: bool = False) -> "Problem": ...
    @property
    def source(self) -> str: ...
    @property
    def scene(self) -> str:
        """The scene file."""
    @property
    def objects(self) -> List[Object]: ...
    @property
    def fingerprint(self) -> str: ...
    def prepare(self) -> None:
        """Builds (or loads from the cache) the arm environment now."""
    def save(self, path: str) -> None: ...

class Move:
    """One transfer of one object with the arm motions that do it."""
    @property
    def object(self) -> str:
        """The object's name."""
    @property
    def object_index(self) -> int: ...
    @property
    def from_pose(self) -> Pose: ...
    @property
    def to_pose(self) -> Pose: ...
    @property
    def grasp(self) -> int: ...
    @property
    def place_grasp(self) -> int: ...
    @property
    def transit_in(self) -> npt.NDArray[np.float64]:
        """(m, dof): the arm empty, to the pick."""
    @property
    def transfer(self) -> npt.NDArray[np.float64]:
        """(m, dof): holding the object, pick to place."""
    @property
    def transit_out(self) -> npt.NDArray[np.float64]:
        """(m, dof): the arm empty, from the place."""
    @property
    def waypoints(self) -> npt.NDArray[np.float64]:
        """(m, dof): transit_in, transfer and transit_out one after the other (rad)."""

class Plan:
    """The moves of a plan, in execution order, for its problem."""
    @staticmethod
    def load(problem: Problem, path: str) -> "Plan": ...
    @property
    def moves(self) -> List[Move]: ...
    @property
    def source(self) -> str: ...
    @property
    def dof(self) -> int: ...
    def save(self, path: str) -> None: ...
    def __len__(self) -> int: ...

class Violation:
    """The first thing wrong with a plan."""
    @property
    def move(self) -> int:
        """The move, or -1 after the last move (the goal)."""
    @property
    def segment(self) -> Optional[str]:
        """'transit_in', 'transfer', 'transit_out', or None."""
    @property
    def waypoint(self) -> int: ...
    @property
    def step(self) -> int: ...
    @property
    def reason(self) -> str: ...
    @property
    def message(self) -> str: ...

class ValidationReport:
    """The outcome of replaying a plan."""
    @property
    def valid(self) -> bool: ...
    @property
    def violation(self) -> Optional[Violation]: ...
    @property
    def states_checked(self) -> int: ...
    @property
    def moves_checked(self) -> int: ...
    def __bool__(self) -> bool: ...

class SolveResult:
    """What solve() did, as `rearrange solve` reports it."""
    @property
    def method(self) -> str: ...
    @property
    def mcr(self) -> Optional[str]: ...
    @property
    def seed(self) -> int: ...
    @property
    def solved(self) -> bool: ...
    @property
    def valid(self) -> Optional[bool]:
        """The validator accepted the plan; None when not solved."""
    @property
    def status(self) -> str: ...
    @property
    def moves(self) -> int: ...
    @property
    def seconds(self) -> float: ...
    @property
    def first_moves(self) -> int: ...
    @property
    def first_seconds(self) -> float: ...
    @property
    def duration(self) -> Optional[float]:
        """Seconds of arm motion of the plan; None when not solved."""
    @property
    def violation(self) -> Optional[str]: ...
    @property
    def labels_computed(self) -> int: ...
    @property
    def precompute_seconds(self) -> float: ...
    @property
    def from_cache(self) -> bool: ...
    @property
    def plan(self) -> Optional[Plan]: ...

def methods() -> List[str]:
    """The method names solve() takes, in the paper's order."""
def mcr_methods() -> List[str]: ...
def mcr_strategies() -> List[str]: ...
def environments() -> List[str]:
    """The benchmark environments benchmark() takes."""
def data_dir() -> str:
    """$REARRANGE_DATA_DIR, else the data folder of this build or installation."""

def solve(problem: Problem, method: str = "birrt-fmrs", time_limit: Optional[float] = 10.0,
          seed: int = 1, mcr: str = "greedy", *, work_limit: int = 0,
          improve: float = 30.0) -> SolveResult:
    """Solves `problem` with one method and validates the plan; Ctrl-C stops it."""
def validate(problem: Problem, plan: Plan, *,
             max_joint_step: Optional[float] = None) -> ValidationReport:
    """Replays `plan` against `problem` with the PlanValidator."""
def export_trajectory(problem: Problem, plan: Plan, *, velocity_scale: float = 1.0,
                      acceleration_scale: float = 1.0,
                      blend_deviation: float = ...) -> Dict[str, Any]:
    """The timed joint trajectory of a valid plan, in `rearrange export`'s JSON layout."""
def view(problem: Problem, plan: Optional[Plan], path: str, *, fps: float = 25.0,
         velocity_scale: float = 1.0, acceleration_scale: float = 1.0) -> Dict[str, Any]:
    """Writes the HTML page of `problem` with `plan` animated; returns a summary."""
def benchmark(env: str, methods: Sequence[str] = (), objects: Sequence[int] = (), runs: int = 3,
              time_limit: Optional[float] = 10.0, seed: int = 1, mcr: str = "greedy", *,
              work_limit: int = 0, improve: float = 30.0, data_dir: Optional[str] = None,
              cache_dir: Optional[str] = None) -> List[Dict[str, Any]]:
    """Runs `rearrange bench`'s protocol in one environment; one dict per run."""
