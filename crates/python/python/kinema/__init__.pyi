"""Type stubs and the reference of `import kinema` (see also docs/python.md)."""

import os
from typing import Any, Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

Translation = Literal["auto", "replace", "add"]
Frames = Union[None, int, Sequence[int], npt.NDArray[np.integer]]

class ParseError(ValueError):
    """A file that does not parse. ``str(error)`` is ``path:line:col: error: message``."""

    line: int
    """1-based line of the first thing the parser could not read past."""
    column: int
    """1-based column, in characters (a tab counts as one)."""
    path: Optional[str]
    """The file, or None for text given as bytes."""
    def __init__(self, message: str, line: int, column: int, path: Optional[str] = None) -> None: ...

class ParseWarning(UserWarning):
    """Something the parser read past; the file still loads. Sent through ``warnings``."""

def load(
    source: Union[str, os.PathLike[str], bytes, bytearray],
    translation: Translation = "auto",
    take: Union[None, str, int] = None,
) -> Motion:
    """Reads a motion file (a path) or its bytes: BVH in every real-world dialect, glTF, FBX,
    told by content. ``take`` picks one of an FBX file's takes by name or index (default:
    the first; ``Motion.takes`` lists them).

    Raises ParseError for a broken file, OSError for one that cannot be read; warnings go
    through ``warnings`` as ParseWarning. ``translation`` is how position channels are read:
    "auto" decides per joint (docs/fk.md), "replace" and "add" force one rule."""

def load_dir(
    path: Union[str, os.PathLike[str]], workers: Optional[int] = None, translation: Translation = "auto"
) -> dict[str, Union[Motion, Exception]]:
    """Every ``.bvh`` under ``path`` (any depth), sorted by path, parsed on ``workers``
    threads (default: one per core) with the GIL released. A file that fails maps to its
    exception (ParseError, OSError) instead of raising."""

def compare(
    a: Motion, b: Motion, align: Literal["none", "root", "yaw"] = "none", offset: Union[None, float, Literal["auto"]] = None
) -> dict[str, Any]:
    """MPJPE of ``b`` against ``a``, as ``kinema compare``. Keys: "mean", "max" (file units),
    "per_joint" (name -> mean error), "per_frame" (float32, per frame of A), "times" (float64,
    A's clock), "matched", "unmatched_a", "unmatched_b" (point names), "offset" (seconds, B's
    time = A's time - offset; "auto" picks the best within +-2 s)."""

class Motion:
    """A BVH motion: a skeleton of joints (parents before children) and End Sites, and F
    frames of C channel values. Points are the joints then the End Sites."""

    names: list[str]
    """Joint names, in file order."""
    parents: npt.NDArray[np.int32]
    """(J,) each joint's parent, -1 for a root."""
    offsets: npt.NDArray[np.float32]
    """(J, 3) each joint's OFFSET."""
    end_sites: tuple[npt.NDArray[np.int32], npt.NDArray[np.float32]]
    """(parents (E,), offsets (E, 3)): the End Sites' parent joints and OFFSETs."""
    point_names: list[str]
    """Joints then End Sites, named as ``kinema positions`` names them (``<parent>_End``,
    ``_End2`` for a second End Site under one joint)."""
    takes: list[str]
    """The file's takes (an FBX file's animation stacks); empty for a file of one motion."""
    take: Optional[str]
    """The take this motion is, or None."""
    point_parents: npt.NDArray[np.int32]
    """(P,) each point's parent point, -1 for a root."""
    channels: list[tuple[int, str]]
    """One (joint index, channel name) per motion column, e.g. (0, "Xposition")."""
    values: npt.NDArray[np.float32]
    """(F, C) the channel values: a read-only view of the motion, no copy."""
    frame_count: int
    frame_time: float
    """Seconds between frames."""
    fps: float
    up_axis: str
    """The axis from the feet to the head, guessed from the pose, with its sign: "x", "-x",
    "y", "-y", "z" or "-z"."""
    units: str
    """"m", "cm", "mm", "in" or "unknown", guessed from the figure's height."""
    height: float
    """The figure's typical height along the up axis, in file units."""
    translation: Translation
    """The translation mode the motion is posed with."""
    path: Optional[str]
    """The file it was read from; None for bytes and motions made from arrays."""

    def positions(self, frames: Frames = None) -> npt.NDArray[np.float32]:
        """World positions of every point: (F, P, 3), or (P, 3) for one frame given by its
        index. Equal to ``kinema positions``. Negative indices count from the end; the work
        runs on every core with the GIL released."""
    def rest_positions(self) -> npt.NDArray[np.float32]:
        """(P, 3) the rest pose: OFFSETs only, no motion."""
    def world_matrices(self, frames: Frames = None) -> npt.NDArray[np.float32]:
        """(F, J, 4, 4) ``world_from_joint`` of every joint, column vectors: the translation
        is ``[..., :3, 3]`` and a point p maps to ``M @ [p, 1]``."""
    def local_rotations(
        self, kind: Literal["quat", "matrix", "6d", "euler"] = "quat", order: str = "zyx"
    ) -> npt.NDArray[np.float32]:
        """Each joint's rotation relative to its parent at every frame.

        "quat": (F, J, 4), w, x, y, z (LAFAN1's ``Anim`` order), unit length.
        "matrix": (F, J, 3, 3), ``R @ v`` rotates a vector of the joint's frame into the
        parent's. "6d": (F, J, 6), the matrix's first two columns, ``[R00, R10, R20, R01,
        R11, R21]`` (Zhou et al. 2019). "euler": (F, J, 3) degrees, intrinsic about the
        axes of ``order`` in that order ("zyx": ``R = Rz(a0) @ Ry(a1) @ Rx(a2)``), each frame
        the equivalent set nearest the previous frame's (no 360-degree wraps)."""
    def local_translations(self) -> npt.NDArray[np.float32]:
        """(F, J, 3) each joint's translation relative to its parent as FK uses it: its
        OFFSET, or its position channels under the translation rule."""
    def sample(self, times: Sequence[float]) -> npt.NDArray[np.float32]:
        """(T, P, 3) positions at ``times`` seconds, as playback shows them: rotations
        slerp and translations lerp between frames, clamped to the clip."""
    def to_bvh(self) -> str:
        """The motion as BVH text, through the writer (numbers read back bit for bit)."""
    def save(self, path: Union[str, os.PathLike[str]]) -> None:
        """Writes the motion as a BVH file, whole or not at all."""
    def lint(self) -> list[dict[str, Any]]:
        """Motion glitches as ``kinema lint`` finds them: dicts of "frame", "time",
        "joint", "kind" (e.g. "rotation-pop", "frozen", "foot-sliding"), "detail", "error"."""
    def convert(
        self,
        *,
        trim: Optional[tuple[int, int]] = None,
        fps: Optional[float] = None,
        scale: Optional[float] = None,
        units: Optional[Literal["m", "cm", "mm", "in"]] = None,
        up: Optional[Literal["x", "-x", "y", "-y", "z", "-z"]] = None,
        translation: Optional[Literal["replace", "add"]] = None,
        rename: Optional[dict[str, str]] = None,
    ) -> Motion:
        """A new motion, converted and checked by FK as ``kinema convert`` does: frames
        ``trim=(start, end)`` (end excluded), resampled at ``fps`` (slerp), lengths times
        ``scale`` or into ``units``, stood ``up`` the axis given, position channels
        rewritten to mean ``translation``, joints renamed. ValueError for a bad option."""
    def fix(
        self,
        *,
        unroll: bool = False,
        fill: bool = False,
        despike: bool = False,
        foot_lock: bool = False,
        lift: bool = False,
        in_place: bool = False,
        keep_facing: bool = False,
        ground: bool = False,
        face: Optional[Literal["x", "-x", "y", "-y", "z", "-z"]] = None,
    ) -> tuple[Motion, list[dict[str, Any]]]:
        """What lint finds, repaired as ``kinema fix`` does. With no fix named, the safe ones:
        ``unroll`` (Euler continuity, positions unchanged), ``fill`` (frozen runs and NaN
        bridged by slerp and lerp), ``despike`` (pops that return); naming any runs only those.
        ``foot_lock`` pins planted feet with two-bone IK (hip, knee, ankle); ``lift`` raises
        the roots where the lowest point dips under the floor, so it stays on it.
        ``in_place`` (turns kept with ``keep_facing``), ``ground`` and ``face`` place the
        motion. Returns the fixed motion and a dict per change: "fix", "joint" ("" for every
        joint), "first_frame", "last_frame", "detail". ValueError for a fix that cannot apply."""
    @staticmethod
    def from_arrays(
        names: Sequence[str],
        parents: npt.ArrayLike,
        offsets: npt.ArrayLike,
        rotations: npt.ArrayLike,
        root_positions: Optional[npt.ArrayLike] = None,
        fps: float = 30.0,
        rotation_kind: Literal["quat", "euler"] = "quat",
        euler_order: str = "zyx",
        end_sites: Optional[tuple[npt.ArrayLike, npt.ArrayLike]] = None,
    ) -> Motion:
        """A motion from arrays: ``parents`` (J,) in pre-order (each subtree contiguous, -1
        for a root), ``offsets`` (J, 3), ``rotations`` (F, J, 4) quaternions w, x, y, z or
        (F, J, 3) Euler degrees in ``euler_order`` with ``rotation_kind="euler"``,
        ``root_positions`` (F, 3) or (F, R, 3) (None: the roots stay at their OFFSET),
        ``end_sites`` (parents (E,), offsets (E, 3)). Channels are each joint's rotations in
        ``euler_order`` (roots with positions first); quaternions become the Euler angles
        nearest the previous frame's. ValueError naming the argument for a wrong shape,
        dtype, order or a non-finite value."""
    def __len__(self) -> int: ...
