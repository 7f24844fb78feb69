#!/usr/bin/env python3
"""Kinema's FBX joints against Blender's bone heads (the peer importer), by hand:

    scripts/peers/compare_fbx_with_blender.py [FBX...]   (default: ../shared/fbx/*.fbx)

Needs Debian's `blender` (3.4) and numpy < 1.24 for its importer: BLENDER_NUMPY names a folder
holding one (`pip install --target DIR "numpy<1.24"`), put on Blender's PYTHONPATH. For each
file Blender reads, at three frames (the first, the tenth, the last), the joints named alike
are compared after the one axis turn (of the 24) and scale that fit them best (Blender converts
to Z up and metres), as a fraction of the figure's height. Prints a Markdown table.
"""

import itertools
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
KINEMA = os.environ.get("KINEMA_BIN", str(REPO / "target/release/kinema"))


def axis_turns():
    axes = np.eye(3)
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1, -1), repeat=3):
            turn = axes[list(perm)] * np.array(signs)[:, None]
            if np.isclose(np.linalg.det(turn), 1.0):
                yield turn


def kinema_joints(path, frame):
    done = subprocess.run(
        [KINEMA, "positions", str(path), "--frame", str(frame), "--format", "json"],
        check=True, capture_output=True, text=True,
    )
    value = json.loads(done.stdout)
    return dict(zip(value["joints"], value["frames"][0]["positions"]))


def main():
    files = [Path(p) for p in sys.argv[1:]] or sorted((REPO / "../shared/fbx").resolve().glob("*.fbx"))
    env = dict(os.environ)
    if os.environ.get("BLENDER_NUMPY"):
        env["PYTHONPATH"] = os.environ["BLENDER_NUMPY"]
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "heads.json"
        subprocess.run(
            ["blender", "-b", "--factory-startup", "--python", str(Path(__file__).with_name("blender_fbx_heads.py")),
             "--", str(out), "0,10,end", *map(str, files)],
            check=True, env=env, capture_output=True,
        )
        report = json.loads(out.read_text())
    print("| file | Blender reads it | joints compared | worst of 3 frames, of the height |")
    print("| --- | --- | ---: | ---: |")
    for path in files:
        entry = report[str(path)]
        if "error" in entry:
            print(f"| {path.name} | no: {entry['error']} | | |")
            continue
        pairs = []
        for frame, heads in entry["frames"].items():
            ours = kinema_joints(path, int(frame))
            names = [n for n in heads if n in ours or n.replace(" ", "_") in ours]
            pairs += [(ours.get(n, ours.get(n.replace(" ", "_"))), heads[n]) for n in names]
        ours = np.array([a for a, _ in pairs], dtype=float)
        theirs = np.array([b for _, b in pairs], dtype=float)
        best = None
        for turn in axis_turns():
            turned = ours @ turn.T
            scale = (turned * theirs).sum() / max((turned * turned).sum(), 1e-30)
            miss = np.linalg.norm(turned * scale - theirs, axis=1)
            if best is None or miss.sum() < best.sum():
                best = miss
        height = np.ptp(theirs, axis=0).max()
        names = len(pairs) // max(len(entry["frames"]), 1)
        print(f"| {path.name} | yes ({entry['import_seconds'] * 1e3:.0f} ms) | {names} | {best.max() / height:.1e} |")


if __name__ == "__main__":
    main()
