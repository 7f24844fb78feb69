#!/usr/bin/env python3
"""Kinema against the Python BVH peers, in one process, side by side.

For each input file, three steps are timed: (a) load, (b) world positions of every joint for
every frame, (c) the two together. Each tool does the work its own way:

    kinema  m = kinema.load(path); m.positions()                  joints + End Sites, float32
    pybvh   b = pybvh.read_bvh_file(path); b.node_positions()     joints + End Sites, float64
    bvhio   root = bvhio.readAsHierarchy(path); then per frame
            root.loadPose(f) and joint.PositionWorld for every joint in root.layout()

Inputs: the LAFAN1 walk (wild/lafan1_walk4_subject1.bvh) and a ~100 MB file made here by
repeating the motion rows of corpus/cmu_14_14_animdraw.bvh (or cmu_01_01_fairmotion.bvh)
until the text reaches the size, `Frames:` rewritten (in a temporary folder). bvhio runs on
the LAFAN1 walk only, once (it takes seconds). Times are the best of N runs.

Also measured: kinema's peak memory for `positions()` on the big file, in a child process
(ru_maxrss after the load and positions, minus ru_maxrss after `import numpy, kinema`),
against the target output bytes + 2.5 x the float32 motion bytes.

Targets: total time >= 20x faster than pybvh, >= 500x faster than bvhio.

    python bench_peers.py                 everything (scripts/bench-python sets this up)
    python bench_peers.py --peers-only    the peers alone (before kinema is installed)
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[3]
PYBVH_TARGET = 20.0
BVHIO_TARGET = 500.0
MEMORY_FACTOR = 2.5


def shared_dir() -> Path:
    if os.environ.get("KINEMA_SHARED"):
        return Path(os.environ["KINEMA_SHARED"])
    return (REPO / ".." / "shared").resolve()


# ---------------------------------------------------------------------------------------------
# Inputs
# ---------------------------------------------------------------------------------------------


def make_big_file(source: Path, target_bytes: int, out: Path) -> int:
    """Writes `source`'s hierarchy with its motion rows repeated until the file has at least
    `target_bytes` bytes; returns the frame count."""
    data = source.read_bytes().replace(b"\r\n", b"\n")
    lines = data.split(b"\n")
    time_line = next(i for i, line in enumerate(lines) if line.strip().startswith(b"Frame Time:"))
    frames_line = next(i for i, line in enumerate(lines) if line.strip().startswith(b"Frames:"))
    rows = [line for line in lines[time_line + 1 :] if line.strip()]
    block = b"\n".join(rows) + b"\n"
    head = lines[:frames_line]
    head_bytes = b"\n".join(head) + b"\n"
    tail_bytes = lines[time_line] + b"\n"
    # Repeat whole blocks, then single rows, until the size is reached.
    room = target_bytes - len(head_bytes) - len(tail_bytes) - len(b"Frames: 10000000\n")
    repeats, left = divmod(max(room, 0), len(block))
    extra = []
    for row in rows:
        if left <= 0:
            break
        extra.append(row)
        left -= len(row) + 1
    frame_count = repeats * len(rows) + len(extra)
    with open(out, "wb") as f:
        f.write(head_bytes)
        f.write(b"Frames: %d\n" % frame_count)
        f.write(tail_bytes)
        for _ in range(repeats):
            f.write(block)
        if extra:
            f.write(b"\n".join(extra) + b"\n")
    return frame_count


# ---------------------------------------------------------------------------------------------
# The tools
# ---------------------------------------------------------------------------------------------


def _best(runs: int, once) -> dict:
    """Best-of-`runs` load, positions and total seconds of `once()` -> (load s, fk s, result)."""
    loads, fks, totals = [], [], []
    result = None
    for _ in range(runs):
        result = None
        gc.collect()
        load, fk, result = once()
        loads.append(load)
        fks.append(fk)
        totals.append(load + fk)
    return {"load": min(loads), "positions": min(fks), "total": min(totals), "runs": runs, "result": result}


def run_kinema(path: Path, runs: int) -> dict:
    import kinema

    def once():
        t0 = time.perf_counter()
        m = kinema.load(str(path))
        t1 = time.perf_counter()
        positions = m.positions()
        t2 = time.perf_counter()
        return t1 - t0, t2 - t1, (list(m.names), positions)

    return _best(runs, once)


def run_pybvh(path: Path, runs: int) -> dict:
    import pybvh

    def once():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # its world-up guess warns on some files
            t0 = time.perf_counter()
            b = pybvh.read_bvh_file(str(path))
            t1 = time.perf_counter()
            positions = b.node_positions()
            t2 = time.perf_counter()
        names = [node.name for node in b.nodes]
        return t1 - t0, t2 - t1, (names, positions)

    return _best(runs, once)


def run_bvhio(path: Path, runs: int) -> dict:
    import bvhio

    def once():
        t0 = time.perf_counter()
        root = bvhio.readAsHierarchy(str(path))
        t1 = time.perf_counter()
        layout = [joint for joint, _, _ in root.layout()]
        frame_count = len(root.Keyframes)
        positions = np.empty((frame_count, len(layout), 3))
        for frame in range(frame_count):
            root.loadPose(frame, recursive=True)
            for k, joint in enumerate(layout):
                p = joint.PositionWorld
                positions[frame, k] = (p.x, p.y, p.z)
        t2 = time.perf_counter()
        return t1 - t0, t2 - t1, ([joint.Name for joint in layout], positions)

    return _best(runs, once)


def agreement(kinema_result, peer_result) -> float | None:
    """Largest distance between kinema's and a peer's position of a joint both name."""
    if kinema_result is None or peer_result is None:
        return None
    k_names, k_pos = kinema_result["result"]
    p_names, p_pos = peer_result["result"]
    index = {name: i for i, name in enumerate(p_names)}
    pairs = [(i, index[name]) for i, name in enumerate(k_names) if name in index]
    if not pairs or k_pos.shape[0] != p_pos.shape[0]:
        return None
    ki, pi = zip(*pairs)
    return float(np.abs(k_pos[:, list(ki)].astype(np.float64) - p_pos[:, list(pi)]).max())


MEMORY_CHILD = r"""
import json, resource, sys
import numpy
import kinema
baseline = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
m = kinema.load(sys.argv[1])
after_load = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
positions = m.positions()
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
try:
    with open("/proc/self/status") as status:
        hwm = int(status.read().split("VmHWM:")[1].split()[0])
except (OSError, IndexError, ValueError):
    hwm = None
print(json.dumps({
    "vm_hwm_kib": hwm,
    "baseline_kib": baseline,
    "after_load_kib": after_load,
    "peak_kib": peak,
    "output_bytes": int(positions.nbytes),
    "motion_bytes": int(m.frame_count) * len(m.channels) * 4,
}))
"""


# Linux carries a process's peak RSS across fork and exec: a child started from this process
# would begin at this process's peak (gigabytes, after pybvh on the big file). A small launcher
# in between starts the measured child from the launcher's own few megabytes instead.
LAUNCHER = "import subprocess, sys; sys.exit(subprocess.call(sys.argv[1:]))"


def kinema_memory(path: Path) -> dict:
    done = subprocess.run(
        [sys.executable, "-c", LAUNCHER, sys.executable, "-c", MEMORY_CHILD, str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode != 0:
        raise RuntimeError(f"the memory child failed: {done.stderr.strip()}")
    return json.loads(done.stdout)


# ---------------------------------------------------------------------------------------------
# Report
# ---------------------------------------------------------------------------------------------


def ms(result, step) -> str:
    return "—" if result is None else f"{result[step] * 1e3:,.1f}"


def ratio(peer, ours, step) -> str:
    if peer is None or ours is None or ours[step] <= 0:
        return "—"
    return f"{peer[step] / ours[step]:,.0f}×"


def table(rows) -> str:
    out = [
        "| input | step | kinema (ms) | pybvh (ms) | bvhio (ms) | pybvh/kinema | bvhio/kinema |",
        "| --- | --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    for label, results in rows:
        k, p, b = results.get("kinema"), results.get("pybvh"), results.get("bvhio")
        for i, step in enumerate(("load", "positions", "total")):
            out.append(
                f"| {label if i == 0 else ''} | {step} | {ms(k, step)} | {ms(p, step)} | {ms(b, step)} "
                f"| {ratio(p, k, step)} | {ratio(b, k, step)} |"
            )
    return "\n".join(out)


def versions(with_kinema: bool) -> str:
    parts = [f"Python {platform.python_version()}", f"numpy {np.__version__}"]
    from importlib import metadata

    for name in (["kinema"] if with_kinema else []) + ["pybvh", "bvhio"]:
        try:
            parts.append(f"{name} {metadata.version(name)}")
        except metadata.PackageNotFoundError:
            version = getattr(sys.modules.get(name), "__version__", None)
            parts.append(f"{name} {version}" if version else f"{name} missing")
    return ", ".join(parts)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=20, help="kinema runs per input (best is shown)")
    parser.add_argument("--pybvh-runs", type=int, default=3, help="pybvh runs on the LAFAN1 walk")
    parser.add_argument("--big-pybvh-runs", type=int, default=1, help="pybvh runs on the big file")
    parser.add_argument("--big-bytes", type=float, default=100e6, help="size of the made file")
    parser.add_argument("--no-big", action="store_true", help="skip the big file")
    parser.add_argument("--no-bvhio", action="store_true", help="skip bvhio (about 6 s)")
    parser.add_argument("--peers-only", action="store_true", help="time the peers alone (no kinema)")
    parser.add_argument("--check", action="store_true", help="exit 1 when a target is missed")
    parser.add_argument("--json", type=Path, help="also write the numbers here")
    args = parser.parse_args()

    with_kinema = not args.peers_only
    if with_kinema:
        try:
            import kinema  # noqa: F401
        except ImportError as error:
            print(f"bench_peers: cannot import kinema ({error}); install it (scripts/bench-python) or pass --peers-only", file=sys.stderr)
            return 2

    shared = shared_dir()
    walk = shared / "wild" / "lafan1_walk4_subject1.bvh"
    sources = [shared / "corpus" / "cmu_14_14_animdraw.bvh", shared / "corpus" / "cmu_01_01_fairmotion.bvh"]
    if not walk.is_file():
        print(f"bench_peers: {walk} is missing (set KINEMA_SHARED to the shared folder)", file=sys.stderr)
        return 2

    print(f"# kinema vs Python BVH peers\n\n{versions(with_kinema)}; {os.cpu_count()} CPUs; {platform.platform()}\n")
    rows, report, failures = [], {}, []

    results = {}
    if with_kinema:
        results["kinema"] = run_kinema(walk, args.runs)
    results["pybvh"] = run_pybvh(walk, args.pybvh_runs)
    if not args.no_bvhio:
        results["bvhio"] = run_bvhio(walk, 1)
    frames = results["pybvh"]["result"][1].shape[0]
    rows.append((f"LAFAN1 walk ({walk.stat().st_size / 1e6:.1f} MB, {frames} frames)", results))
    report["lafan1"] = results

    big_label = None
    with tempfile.TemporaryDirectory(prefix="kinema-bench-") as scratch:
        if not args.no_big:
            source = next((s for s in sources if s.is_file()), None)
            if source is None:
                print("bench_peers: no source for the big file; skipping it", file=sys.stderr)
            else:
                big = Path(scratch) / "big.bvh"
                big_frames = make_big_file(source, int(args.big_bytes), big)
                big_results = {}
                if with_kinema:
                    big_results["kinema"] = run_kinema(big, args.runs)
                big_results["pybvh"] = run_pybvh(big, args.big_pybvh_runs)
                big_label = f"{source.name} × rows ({big.stat().st_size / 1e6:.0f} MB, {big_frames} frames)"
                rows.append((big_label, big_results))
                report["big"] = big_results
                if with_kinema:
                    report["memory"] = kinema_memory(big)

        print(table(rows))
        print()
        for label, results in rows:
            for peer in ("pybvh", "bvhio"):
                difference = agreement(results.get("kinema"), results.get(peer))
                if difference is not None:
                    print(f"- {label}: largest joint position difference, kinema vs {peer}: {difference:.2e} file units")

        if with_kinema:
            for label, results in rows:
                k = results["kinema"]
                for peer, target in (("pybvh", PYBVH_TARGET), ("bvhio", BVHIO_TARGET)):
                    if peer in results:
                        speedup = results[peer]["total"] / k["total"]
                        verdict = "ok" if speedup >= target else "MISSED"
                        print(f"- {label}: {speedup:,.0f}× faster than {peer} in total (target ≥{target:.0f}×): {verdict}")
                        if speedup < target:
                            failures.append(f"{peer} on {label}")
            if "memory" in report:
                mem = report["memory"]
                grown = (mem["peak_kib"] - mem["baseline_kib"]) * 1024
                budget = mem["output_bytes"] + MEMORY_FACTOR * mem["motion_bytes"]
                verdict = "ok" if grown <= budget else "MISSED"
                print(
                    f"- kinema peak memory, load + positions() of the big file (child process, ru_maxrss): "
                    f"{grown / 1e6:,.1f} MB above the interpreter + numpy + kinema baseline of "
                    f"{mem['baseline_kib'] * 1024 / 1e6:,.1f} MB ({(mem['after_load_kib'] - mem['baseline_kib']) * 1024 / 1e6:,.1f} MB after the load); "
                    f"target ≤ output {mem['output_bytes'] / 1e6:,.1f} MB + {MEMORY_FACTOR} × motion "
                    f"{mem['motion_bytes'] / 1e6:,.1f} MB = {budget / 1e6:,.1f} MB: {verdict}"
                )
                if grown > budget:
                    failures.append("memory")

    if args.json:
        clean = {
            name: ({tool: {k: v for k, v in r.items() if k != "result"} for tool, r in value.items()} if name != "memory" else value)
            for name, value in report.items()
        }
        args.json.write_text(json.dumps(clean, indent=2))
    if failures and args.check:
        print(f"\nmissed: {', '.join(failures)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
