"""Shared set-up for the `kinema` Python tests: where the real BVH files are, the `kinema`
command line to compare with, and an independent NumPy reference for FK and rotations.

Files: `KINEMA_SHARED` (else `<repo>/../shared`) when it holds `corpus/MANIFEST.tsv`: valid
files are `corpus/*.bvh` + `wild/*.bvh`, listed-as-broken files `malformed/*.bvh` +
`wild/malformed/*.bvh`. Otherwise the vendored subset: `tests/data/*.bvh` and
`tests/data/malformed/*.bvh`. A test of one particular file skips only when neither set has it.

The CLI: `KINEMA_BIN`, else `<repo>/target/debug/kinema`. Tests that compare with it fail (not
skip) when it is missing: build it with `cargo build` first.

The helpers are handed to tests as the `ref` fixture (a namespace), so that no test module
imports this file.
"""

from __future__ import annotations

import json
import os
import subprocess
import threading
import types
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import kinema  # noqa: F401  (an import error here should stop the run loudly)

REPO = Path(__file__).resolve().parents[3]

# Files at least this big are compared with the CLI on their first FIRST_FRAMES frames only.
BIG_FILE_BYTES = 2_000_000
FIRST_FRAMES = 200


# ---------------------------------------------------------------------------------------------
# Where the files are
# ---------------------------------------------------------------------------------------------


def _shared_dir() -> Path | None:
    base = Path(os.environ["KINEMA_SHARED"]) if os.environ.get("KINEMA_SHARED") else REPO / ".." / "shared"
    return base.resolve() if (base / "corpus" / "MANIFEST.tsv").is_file() else None


def _bvh_in(folder: Path) -> list[Path]:
    if not folder.is_dir():
        return []
    return sorted(p for p in folder.iterdir() if p.is_file() and p.suffix.lower() == ".bvh")


SHARED = _shared_dir()
VENDORED = REPO / "tests" / "data"
if SHARED is not None:
    VALID = _bvh_in(SHARED / "corpus") + _bvh_in(SHARED / "wild")
    LISTED_BROKEN = _bvh_in(SHARED / "malformed") + _bvh_in(SHARED / "wild" / "malformed")
    SET_NAME = f"full set in {SHARED}"
else:
    VALID = _bvh_in(VENDORED)
    LISTED_BROKEN = _bvh_in(VENDORED / "malformed")
    SET_NAME = f"vendored subset in {VENDORED}"

_SEARCH = [
    VENDORED,
    VENDORED / "malformed",
    *(
        [SHARED / "corpus", SHARED / "wild", SHARED / "malformed", SHARED / "wild" / "malformed"]
        if SHARED is not None
        else []
    ),
]


def find_file(name: str) -> Path | None:
    """A file by its name, in the vendored subset or the full set."""
    for folder in _SEARCH:
        if (folder / name).is_file():
            return folder / name
    return None


def need_file(name: str) -> Path:
    """The file, or skip the test (only the full set has it)."""
    path = find_file(name)
    if path is None:
        pytest.skip(f"{name} is only in ../shared, which is not here ({SET_NAME})")
    return path


def file_id(path: Path) -> str:
    return f"{path.parent.name}/{path.name}"


def is_big(path: Path) -> bool:
    return path.stat().st_size >= BIG_FILE_BYTES


def checked_frames(path: Path, frame_count: int) -> list[int] | None:
    """The frames the CLI comparisons use: all (None) for small files, else the first 200."""
    if not is_big(path):
        return None
    return list(range(min(FIRST_FRAMES, frame_count)))


def tolerance(motion) -> float:
    return 1e-4 * max(float(motion.height), 1.0)


def pytest_report_header(config):
    return f"kinema tests: {len(VALID)} valid and {len(LISTED_BROKEN)} listed-broken files from the {SET_NAME}"


def pytest_generate_tests(metafunc):
    if "valid_path" in metafunc.fixturenames:
        metafunc.parametrize("valid_path", VALID, ids=[file_id(p) for p in VALID])
    if "cmu_path" in metafunc.fixturenames:
        cmu = [p for p in VALID if p.name.startswith("cmu")]
        metafunc.parametrize("cmu_path", cmu, ids=[file_id(p) for p in cmu])
    if "listed_broken_path" in metafunc.fixturenames:
        metafunc.parametrize(
            "listed_broken_path", LISTED_BROKEN, ids=[file_id(p) for p in LISTED_BROKEN]
        )


# ---------------------------------------------------------------------------------------------
# The command line
# ---------------------------------------------------------------------------------------------


def _kinema_bin() -> Path:
    if os.environ.get("KINEMA_BIN"):
        return Path(os.environ["KINEMA_BIN"])
    return REPO / "target" / "debug" / "kinema"


class Cli:
    """`kinema` subcommands on real files, each result computed once per session."""

    def __init__(self, exe: Path, scratch: Path):
        self.exe = exe
        self.scratch = scratch
        self._cache: dict = {}
        self._lock = threading.Lock()
        self._counter = 0

    def run(self, *args: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            [str(self.exe), *map(str, args)], capture_output=True, text=True, timeout=300
        )

    def _cached(self, key, compute):
        with self._lock:
            if key in self._cache:
                return self._cache[key]
        value = compute()
        with self._lock:
            self._cache[key] = value
        return value

    def _scratch_file(self, stem: str) -> Path:
        with self._lock:
            self._counter += 1
            return self.scratch / f"{self._counter}_{stem}"

    def positions(self, path: Path, frames: list[int] | None = None):
        """(float32 (F,P,3), point names) from `kinema positions --format npy`."""
        key = ("positions", str(path), None if frames is None else tuple(frames))

        def compute():
            out = self._scratch_file(Path(path).stem + ".npy")
            selection = ["--all"] if frames is None else [a for f in frames for a in ("--frame", str(f))]
            done = self.run("positions", path, *selection, "--format", "npy", "-o", out)
            assert done.returncode == 0, f"kinema positions {path}: {done.stderr}"
            array = np.load(out)
            names = json.loads(out.with_suffix(".json").read_text())
            out.unlink()
            out.with_suffix(".json").unlink()
            return array, names

        return self._cached(key, compute)

    def info(self, path: Path) -> dict:
        def compute():
            done = self.run("info", path, "--json")
            assert done.returncode == 0, f"kinema info {path}: {done.stderr}"
            return json.loads(done.stdout)

        return self._cached(("info", str(path)), compute)

    def check(self, path: Path) -> tuple[int, list[str]]:
        """Exit code and output lines of `kinema check FILE`."""

        def compute():
            done = self.run("check", path)
            return done.returncode, [line for line in done.stdout.splitlines() if line.strip()]

        return self._cached(("check", str(path)), compute)

    def lint(self, path: Path) -> list[dict]:
        def compute():
            done = self.run("lint", path, "--json")
            assert done.returncode in (0, 1), f"kinema lint {path}: {done.stderr}"
            return json.loads(done.stdout)

        return self._cached(("lint", str(path)), compute)

    def prefetch(self, jobs):
        """Runs (method, args) pairs on the machine's cores, filling the cache."""

        def run(job):
            try:
                job[0](*job[1])
            except Exception:  # noqa: BLE001  the test that needs it runs it again and fails
                pass

        with ThreadPoolExecutor(max_workers=max(2, os.cpu_count() or 2)) as pool:
            list(pool.map(run, jobs))


@pytest.fixture(scope="session")
def cli(tmp_path_factory) -> Cli:
    exe = _kinema_bin()
    if not exe.is_file() or not os.access(exe, os.X_OK):
        pytest.fail(
            f"the kinema command line is not at {exe}: build it (`cargo build` in {REPO}) or set "
            "KINEMA_BIN to its path; the Python tests compare with it",
            pytrace=False,
        )
    return Cli(exe, tmp_path_factory.mktemp("cli"))


@pytest.fixture(scope="session")
def cli_valid(cli) -> Cli:
    """The CLI with positions and info of every valid file computed up front, in parallel."""
    cli.prefetch([(cli.info, (path,)) for path in VALID] + [(cli.check, (path,)) for path in VALID])
    jobs = []
    for path in VALID:
        frames = None
        if is_big(path):
            frames = list(range(min(FIRST_FRAMES, cli.info(path)["frames"])))
        jobs.append((cli.positions, (path, frames)))
    cli.prefetch(jobs)
    return cli


# ---------------------------------------------------------------------------------------------
# Motions, loaded once per session
# ---------------------------------------------------------------------------------------------

_motions: dict = {}
_motions_lock = threading.Lock()


def load_cached(path: Path, translation: str = "auto"):
    """`kinema.load(path, translation)`, once per session (tests must not change it)."""
    key = (str(path), translation)
    with _motions_lock:
        if key in _motions:
            return _motions[key]
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", kinema.ParseWarning)
        motion = kinema.load(str(path), translation=translation)
    with _motions_lock:
        _motions[key] = motion
    return motion


# ---------------------------------------------------------------------------------------------
# The NumPy reference
# ---------------------------------------------------------------------------------------------

AXIS_INDEX = {"X": 0, "Y": 1, "Z": 2, "x": 0, "y": 1, "z": 2}


def axis_rotation(axis: str, degrees) -> np.ndarray:
    """(…,3,3) rotation about X, Y or Z by `degrees` (active, column vectors)."""
    a = np.radians(np.asarray(degrees, dtype=np.float64))
    c, s = np.cos(a), np.sin(a)
    one, zero = np.ones_like(a), np.zeros_like(a)
    i = AXIS_INDEX[axis]
    if i == 0:
        rows = [[one, zero, zero], [zero, c, -s], [zero, s, c]]
    elif i == 1:
        rows = [[c, zero, s], [zero, one, zero], [-s, zero, c]]
    else:
        rows = [[c, -s, zero], [s, c, zero], [zero, zero, one]]
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def euler_to_matrix(angles, order: str) -> np.ndarray:
    """(…,3) degrees, intrinsic in `order`: R = R_order[0](a0) · R_order[1](a1) · R_order[2](a2)."""
    angles = np.asarray(angles, dtype=np.float64)
    m = axis_rotation(order[0], angles[..., 0])
    m = m @ axis_rotation(order[1], angles[..., 1])
    return m @ axis_rotation(order[2], angles[..., 2])


def quat_to_matrix(q) -> np.ndarray:
    """(…,4) w,x,y,z (normalised here) to (…,3,3)."""
    q = np.asarray(q, dtype=np.float64)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    rows = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def slerp(q0, q1, t: float) -> np.ndarray:
    """Shortest-arc slerp of (…,4) unit quaternions."""
    q0 = np.asarray(q0, dtype=np.float64)
    q1 = np.asarray(q1, dtype=np.float64)
    dot = np.sum(q0 * q1, axis=-1, keepdims=True)
    q1 = np.where(dot < 0, -q1, q1)
    dot = np.abs(dot)
    theta = np.arccos(np.clip(dot, -1.0, 1.0))
    sin = np.sin(theta)
    small = sin < 1e-9
    a = np.where(small, 1 - t, np.sin((1 - t) * theta) / np.where(small, 1, sin))
    b = np.where(small, t, np.sin(t * theta) / np.where(small, 1, sin))
    out = a * q0 + b * q1
    return out / np.linalg.norm(out, axis=-1, keepdims=True)


def local_transforms(motion, translation, frames=None):
    """Each joint's local rotation (F,J,3,3) and translation (F,J,3), from the channels.

    R is the product of the rotation channels in CHANNELS order; t is OFFSET, with the position
    channels replacing its axes ("replace") or added to them ("add"). `translation` is one of
    those two words for every joint, or a dict joint name -> word (what `kinema info` says
    "auto" chose).
    """
    if isinstance(translation, str):
        assert translation in ("replace", "add")
        rule = [translation] * len(motion.names)
    else:
        rule = [translation.get(name, "replace") for name in motion.names]
    values = np.asarray(motion.values, dtype=np.float64)
    if frames is not None:
        values = values[np.asarray(frames, dtype=np.int64)]
    frame_count = values.shape[0]
    offsets = np.asarray(motion.offsets, dtype=np.float64)
    joint_count = offsets.shape[0]
    rotations = np.tile(np.eye(3), (frame_count, joint_count, 1, 1))
    translations = np.tile(offsets, (frame_count, 1, 1))
    for column, (joint, kind) in enumerate(motion.channels):
        axis = AXIS_INDEX[kind[0]]
        if kind.endswith("rotation"):
            rotations[:, joint] = rotations[:, joint] @ axis_rotation(kind[0], values[:, column])
        elif kind.endswith("position"):
            if rule[joint] == "replace":
                translations[:, joint, axis] = values[:, column]
            else:
                translations[:, joint, axis] += values[:, column]
        else:
            raise AssertionError(f"unknown channel kind {kind!r}")
    return rotations, translations


def compose(parents, rotations, translations, end_parents, end_offsets):
    """FK from local rotations (F,J,3,3) and translations (F,J,3): world matrices (F,J,4,4) and
    the positions of joints then End Sites (F,P,3), in float64."""
    frame_count, joint_count = rotations.shape[:2]
    world = np.zeros((frame_count, joint_count, 4, 4))
    local = np.zeros((frame_count, 4, 4))
    local[:, 3, 3] = 1.0
    for joint in range(joint_count):
        local[:, :3, :3] = rotations[:, joint]
        local[:, :3, 3] = translations[:, joint]
        parent = int(parents[joint])
        world[:, joint] = local if parent < 0 else world[:, parent] @ local
    end_parents = np.asarray(end_parents, dtype=np.int64)
    end_offsets = np.asarray(end_offsets, dtype=np.float64)
    parent_world = world[:, end_parents]  # (F,E,4,4)
    ends = np.einsum("fekl,el->fek", parent_world[..., :3, :3], end_offsets) + parent_world[..., :3, 3]
    points = np.concatenate([world[:, :, :3, 3], ends], axis=1)
    return world, points


def fk(motion, translation, frames=None):
    """Independent FK of a loaded motion: (world matrices (F,J,4,4), points (F,P,3))."""
    rotations, translations = local_transforms(motion, translation, frames)
    end_parents, end_offsets = motion.end_sites
    return compose(motion.parents, rotations, translations, end_parents, end_offsets)


def assert_close(actual, expected, atol: float, what: str):
    actual = np.asarray(actual, dtype=np.float64)
    expected = np.asarray(expected, dtype=np.float64)
    assert actual.shape == expected.shape, f"{what}: shape {actual.shape} != {expected.shape}"
    if actual.size == 0:
        return
    error = np.abs(actual - expected)
    worst = np.unravel_index(np.argmax(error), error.shape)
    assert error[worst] <= atol, (
        f"{what}: off by {error[worst]:.3g} (tolerance {atol:.3g}) at index {tuple(map(int, worst))}: "
        f"{actual[worst]!r} vs {expected[worst]!r}"
    )


@pytest.fixture(scope="session")
def ref():
    """The helpers above, for the test modules."""
    return types.SimpleNamespace(
        VALID=VALID,
        LISTED_BROKEN=LISTED_BROKEN,
        SHARED=SHARED,
        REPO=REPO,
        find_file=find_file,
        need_file=need_file,
        is_big=is_big,
        checked_frames=checked_frames,
        tolerance=tolerance,
        load=load_cached,
        axis_rotation=axis_rotation,
        euler_to_matrix=euler_to_matrix,
        quat_to_matrix=quat_to_matrix,
        slerp=slerp,
        local_transforms=local_transforms,
        compose=compose,
        fk=fk,
        assert_close=assert_close,
        FIRST_FRAMES=FIRST_FRAMES,
    )
