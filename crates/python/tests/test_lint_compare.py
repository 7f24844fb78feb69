"""`Motion.lint()` against `kinema lint --json`, and `kinema.compare` against itself, a
converted copy and `kinema compare --json`."""

import json

import numpy as np
import pytest

import kinema

# Findings of four kinds and none (foot-sliding, rotation-pop; below-floor, root-pop; frozen;
# 155 of them on the 165-joint MocapNET take; a file with no frames).
LINT_FILES = [
    "cmu_12_01_walk_crlf.bvh",
    "pybvh_full_precision_frame_time.bvh",
    "fairmotion_pfnn_hierarchy.bvh",
    "mocapnet_gesture_help_165j.bvh",
    "bvhio_bar_truncated.bvh",
]
KEYS = {"frame", "time", "joint", "kind", "detail", "error"}


@pytest.mark.parametrize("name", LINT_FILES)
def test_lint_matches_the_cli(name, ref, cli):
    path = ref.need_file(name)
    found = ref.load(path).lint()
    expected = cli.lint(path)
    assert isinstance(found, list)
    assert len(found) == len(expected)
    for got, want in zip(found, expected):
        assert set(got) == KEYS
        assert isinstance(got["frame"], int) and isinstance(got["error"], bool)
        assert (got["frame"], got["joint"], got["kind"], got["detail"], got["error"]) == (
            want["frame"],
            want["joint"],
            want["kind"],
            want["detail"],
            want["error"],
        )
        assert got["time"] == pytest.approx(want["time"], abs=1e-9)


def test_lint_finds_an_injected_pop(ref):
    m = ref.load(ref.need_file("cmu_12_01_walk_crlf.bvh"))
    column = next(c for c, (joint, kind) in enumerate(m.channels) if m.names[joint] == "LeftArm" and kind == "Zrotation")
    lines = m.to_bvh().splitlines()
    first_row = next(i for i, line in enumerate(lines) if line.startswith("Frame Time:")) + 1
    row = [float(v) for v in m.values[200]]
    row[column] += 180.0
    lines[first_row + 200] = " ".join(repr(v) for v in row)
    glitched = kinema.load(("\n".join(lines) + "\n").encode())
    assert glitched.values[200, column] == pytest.approx(m.values[200, column] + 180.0)
    findings = glitched.lint()
    assert (200, "LeftArm", "rotation-pop") in {(f["frame"], f["joint"], f["kind"]) for f in findings}
    assert any(f["error"] for f in findings)


# -- compare ----------------------------------------------------------------------------------


def test_compare_with_itself_is_zero(ref):
    a = ref.load(ref.need_file("cmu_12_01_walk_crlf.bvh"))
    result = kinema.compare(a, a)
    assert result["mean"] == 0.0 and result["max"] == 0.0
    assert result["matched"] == a.point_names
    assert result["unmatched_a"] == [] and result["unmatched_b"] == []
    assert set(result["per_joint"]) == set(a.point_names)
    assert all(value == 0.0 for value in result["per_joint"].values())
    per_frame, times = result["per_frame"], result["times"]
    assert per_frame.dtype == np.float32 and per_frame.shape == (a.frame_count,)
    assert times.dtype == np.float64 and times.shape == (a.frame_count,)
    np.testing.assert_array_equal(per_frame, np.zeros(a.frame_count, dtype=np.float32))
    np.testing.assert_allclose(times, np.arange(a.frame_count) * a.frame_time, rtol=1e-12, atol=1e-12)
    assert isinstance(result["mean"], float) and isinstance(result["max"], float)


def test_compare_with_an_unscaled_conversion_is_zero(ref):
    a = ref.load(ref.need_file("cmu_12_01_walk_crlf.bvh"))
    result = kinema.compare(a, a.convert(scale=1.0))
    assert result["mean"] <= ref.tolerance(a)
    assert result["max"] <= ref.tolerance(a)


@pytest.mark.parametrize("align, offset", [("none", 0.0), ("root", 0.05), ("yaw", -0.1)])
def test_compare_matches_the_cli(align, offset, ref, cli, tmp_path):
    path_a = ref.need_file("cmu_12_01_walk_crlf.bvh")
    a = ref.load(path_a)
    b = a.convert(trim=(5, 400), scale=1.02, rename={"LeftArm": "mixamorig:LeftArm"})
    path_b = tmp_path / "b.bvh"
    b.save(path_b)
    result = kinema.compare(a, kinema.load(str(path_b)), align=align, offset=offset)
    done = cli.run("compare", path_a, path_b, "--align", align, "--offset", repr(offset), "--json")
    assert done.returncode == 0, done.stderr
    want = json.loads(done.stdout)
    assert result["mean"] == pytest.approx(want["mean"], rel=1e-5, abs=1e-6)
    assert result["max"] == pytest.approx(want["max"], rel=1e-5, abs=1e-6)
    assert len(result["matched"]) == want["matched"]
    assert result["unmatched_a"] == want["unmatched_a"]
    assert result["unmatched_b"] == want["unmatched_b"]
    assert set(result["per_joint"]) == set(want["per_joint"])
    for name, value in want["per_joint"].items():
        assert result["per_joint"][name] == pytest.approx(value, rel=1e-5, abs=1e-6), name
    np.testing.assert_allclose(result["per_frame"], [f["mpjpe"] for f in want["per_frame"]], rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(result["times"], [f["time"] for f in want["per_frame"]], rtol=1e-12, atol=1e-12)
    assert result["mean"] > 0.0


def test_compare_rejects_bad_options(ref):
    a = ref.load(ref.need_file("cmu_12_01_walk_crlf.bvh"))
    with pytest.raises(ValueError):
        kinema.compare(a, a, align="sideways")
    with pytest.raises(ValueError):
        kinema.compare(a, a, offset=float("nan"))
    with pytest.raises(ValueError):
        kinema.compare(a, a, offset=1e6)  # the clips no longer overlap
