# Type stubs for the clamber module (compiled part: clamber._core). Units: metres, seconds.
import os
from typing import Any, Callable, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

PathLike = Union[str, os.PathLike]

class InputError(ValueError):
    """Bad input: the one-line message the CLI prints before exiting 2."""

class PlanningFailure(RuntimeError):
    """No motion could be found (the CLI's exit 1)."""

class Scene:
    """A loaded scene.json (clamber.scene/1)."""
    @property
    def path(self) -> str: ...
    @property
    def mesh_path(self) -> str: ...
    @property
    def space(self) -> str: ...          # "2d" or "3d"
    @property
    def character(self) -> str: ...
    @property
    def seed(self) -> int: ...           # the scene's planner.seed
    @property
    def time_limit(self) -> float: ...   # the scene's planner.time_limit_s

class Result:
    """The outcome of plan()."""
    @property
    def solved(self) -> bool: ...
    @property
    def verified(self) -> bool: ...
    @property
    def report(self) -> dict[str, Any]: ...           # report.json
    @property
    def failure(self) -> str: ...                     # "" when solved
    @property
    def fps(self) -> float: ...
    @property
    def joints(self) -> npt.NDArray[np.float64]: ...  # (frames, joints, 3), the scene's axes
    @property
    def q(self) -> npt.NDArray[np.float64]: ...       # (frames, dof)
    @property
    def modes(self) -> list[str]: ...
    @property
    def contacts(self) -> list[list[Tuple[str, int]]]: ...  # per frame: (effector, grasp id)
    @property
    def joint_names(self) -> list[str]: ...
    def save(self, outdir: PathLike, partial: bool = False) -> None: ...

class Field(TypedDict):
    distance: npt.NDArray[np.float32]   # [i, j, k] metres to the goal; -1 occupied or unreached
    occupied: npt.NDArray[np.bool_]     # [i, j, k]
    transform: npt.NDArray[np.float64]  # 4x4: (i, j, k, 1) -> internal-frame point (+Y up)
    voxel_size: float
    goal: Tuple[float, float, float]    # internal frame
    goal_index: Tuple[int, int, int]
    reached_cells: int

class Grasps(TypedDict):
    p: npt.NDArray[np.float64]          # (n, 3) metres, the mesh file's axes
    n: npt.NDArray[np.float64]          # (n, 3) outward unit normals
    type: npt.NDArray[np.str_]          # "load", "pendent" or "hybrid"
    score: npt.NDArray[np.float64]      # (n,) in [0, 1]
    face: npt.NDArray[np.int32]         # (n,) source triangle, file order

def load_scene(path: PathLike) -> Scene: ...
def plan(scene: Scene, seed: int = 1, time_limit: float = 60.0,
         progress: Optional[Callable[[str], None]] = None) -> Result: ...
def verify(scene: Scene, motion: Union[Result, PathLike]) -> dict[str, Any]: ...
def field(mesh: PathLike, voxel: float, goal: Sequence[float], up: str = "y", scale: float = 1.0,
          memory_cap_gb: float = 4.0) -> Field: ...
def grasps(mesh: PathLike, up: str = "y", scale: float = 1.0) -> Grasps: ...
