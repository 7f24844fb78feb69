"""Motion.fix: the fixes of `kinema fix`, on a real take with glitches written into its text."""

import numpy as np
import pytest

import kinema

FLIP_FRAME = 40


def _with_flip(ref):
    """The jumping jacks with LeftElbow's Zrotation turned 180° at one frame, and the clean take."""
    clean = kinema.load(ref.need_file("cmu_jumping_jacks_animdraw.bvh"))
    column = next(i for i, (joint, kind) in enumerate(clean.channels) if clean.names[joint] == "LeftElbow" and kind == "Zrotation")
    lines = clean.to_bvh().splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("Frame Time:")) + 1
    values = lines[first + FLIP_FRAME].split()
    values[column] = repr(float(values[column]) + 180.0)
    lines[first + FLIP_FRAME] = " ".join(values)
    return clean, kinema.load(("\n".join(lines) + "\n").encode())


def test_the_safe_fixes_take_out_a_spike_and_leave_the_rest(ref):
    clean, broken = _with_flip(ref)
    assert any(f["kind"] == "rotation-pop" and f["frame"] == FLIP_FRAME for f in broken.lint())
    fixed, changes = broken.fix()
    assert any(c["fix"] == "despike" and c["joint"] == "LeftElbow" and c["first_frame"] == FLIP_FRAME for c in changes), changes
    assert not any(f["kind"] == "rotation-pop" for f in fixed.lint())
    untouched = [f for f in range(broken.frame_count) if abs(f - FLIP_FRAME) > 1]
    np.testing.assert_array_equal(fixed.values[untouched], broken.values[untouched])
    error = np.linalg.norm(fixed.positions([FLIP_FRAME]) - clean.positions([FLIP_FRAME]), axis=-1).max()
    assert error < 0.02 * clean.height


def test_naming_a_fix_runs_only_that_one(ref):
    _, broken = _with_flip(ref)
    fixed, changes = broken.fix(unroll=True)
    assert changes and all(c["fix"] == "unroll" for c in changes)
    # Unrolling moves no point.
    np.testing.assert_allclose(fixed.positions(), broken.positions(), atol=1e-4 * broken.height)


def test_in_place_and_ground(ref):
    walk = kinema.load(ref.need_file("cmu_12_01_walk_crlf.bvh"))
    placed, changes = walk.fix(in_place=True, ground=True)
    assert {c["fix"] for c in changes} == {"in-place", "ground"}
    roots = placed.positions()[:, 0]
    assert np.ptp(roots[:, 0]) < 1e-2 and np.ptp(roots[:, 2]) < 1e-2, "the root stays on its spot"
    lowest = placed.positions()[..., 1].min(axis=1)
    assert abs(np.median(lowest)) < 1e-2, "the floor is at 0"


@pytest.mark.parametrize("options", [{"face": "y"}, {"face": "w"}, {"keep_facing": True}])
def test_a_fix_that_cannot_apply_is_a_value_error(options, ref):
    walk = kinema.load(ref.need_file("cmu_12_01_walk_crlf.bvh"))
    with pytest.raises(ValueError):
        walk.fix(**options)


def test_foot_lock_pins_the_planted_feet(ref):
    walk = kinema.load(ref.need_file("cmu_12_01_walk_crlf.bvh"))
    locked, changes = walk.fix(foot_lock=True)
    locks = [c for c in changes if c["fix"] == "foot-lock"]
    assert len(locks) >= 2
    ankle = walk.point_names.index(locks[0]["joint"])
    first, last = locks[0]["first_frame"], locks[0]["last_frame"]
    quarter = (last - first) // 4
    middle = locked.positions(range(first + quarter, last - quarter + 1))[:, ankle]
    assert np.linalg.norm(middle - middle.mean(axis=0), axis=-1).max() < 1e-3 * walk.height
    with pytest.raises(ValueError, match="no leg"):
        kinema.load(ref.need_file("bvh_anim_test_simple.bvh")).fix(foot_lock=True)


def test_lift_takes_a_dip_under_the_floor_out(ref):
    clean = kinema.load(ref.need_file("cmu_jumping_jacks_animdraw.bvh"))
    column = next(i for i, (joint, kind) in enumerate(clean.channels) if joint == 0 and kind == "Yposition")
    lines = clean.to_bvh().splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("Frame Time:")) + 1
    dip = range(50, 61)
    for frame in dip:
        values = lines[first + frame].split()
        # A smooth dip a fifth of the figure's height deep at frame 55.
        depth = 0.2 * clean.height * np.sin(np.pi * (frame - 49) / 12)
        values[column] = repr(float(float(values[column]) - depth))
        lines[first + frame] = " ".join(values)
    dipped = kinema.load(("\n".join(lines) + "\n").encode())
    assert any(f["kind"] == "below-floor" for f in dipped.lint())
    fixed, changes = dipped.fix(lift=True)
    assert changes and all(c["fix"] == "lift" for c in changes), changes
    assert not any(f["kind"] == "below-floor" for f in fixed.lint())
    # The lift covers each whole dip (from where the lowest point goes under the floor to
    # where it is back): the frames outside what it reports keep their values.
    lifted = {f for c in changes for f in range(c["first_frame"], c["last_frame"] + 1)}
    assert set(dip) <= lifted, (sorted(lifted), list(dip))
    outside = [f for f in range(dipped.frame_count) if f not in lifted]
    np.testing.assert_array_equal(fixed.values[outside], dipped.values[outside])
