"""`Motion.convert`: trim, resample, scale, units, up axis, translation rule and renames, each
checked against the original's positions; bad options raise ValueError."""

import numpy as np
import pytest

import kinema

WALK = "cmu_12_01_walk_crlf.bvh"
METRES = {"m": 1.0, "cm": 0.01, "mm": 0.001, "in": 0.0254}


@pytest.fixture(scope="module")
def walk(ref):
    return ref.load(ref.need_file(WALK))


def _first(ref, predicate, what):
    for path in ref.VALID:
        m = ref.load(path)
        if m.frame_count >= 2 and predicate(m):
            return m
    pytest.skip(f"no file in this set is {what}")


def test_convert_returns_a_new_motion(walk):
    before = walk.values.copy()
    converted = walk.convert(scale=2.0)
    assert isinstance(converted, kinema.Motion) and converted is not walk
    np.testing.assert_array_equal(walk.values, before)


def test_trim(walk, ref):
    trimmed = walk.convert(trim=(10, 50))
    assert trimmed.frame_count == 40
    assert trimmed.frame_time == walk.frame_time
    ref.assert_close(trimmed.positions(), walk.positions(range(10, 50)), ref.tolerance(walk), "trimmed")


def test_resample(walk, ref):
    resampled = walk.convert(fps=30.0)
    duration = (walk.frame_count - 1) * walk.frame_time
    count = int(np.floor(duration * 30.0 + 1e-9)) + 1
    assert resampled.frame_count == count
    assert resampled.fps == pytest.approx(30.0)
    expected = walk.sample(np.arange(count) / 30.0)
    ref.assert_close(resampled.positions(), expected, 10 * ref.tolerance(walk), "resampled at 30 fps")


def test_trim_then_resample(walk, ref):
    converted = walk.convert(trim=(100, 300), fps=50.0)
    duration = 199 * walk.frame_time
    count = int(np.floor(duration * 50.0 + 1e-9)) + 1
    assert converted.frame_count == count
    expected = walk.sample(100 * walk.frame_time + np.arange(count) / 50.0)
    ref.assert_close(converted.positions(), expected, 10 * ref.tolerance(walk), "trimmed and resampled")


def test_scale(walk, ref):
    scaled = walk.convert(scale=2.5)
    ref.assert_close(scaled.positions(), 2.5 * walk.positions().astype(np.float64), 2.5 * ref.tolerance(walk), "scaled")
    assert scaled.height == pytest.approx(2.5 * walk.height, rel=1e-4)
    np.testing.assert_allclose(scaled.offsets, 2.5 * walk.offsets, rtol=1e-6, atol=1e-6)


def test_units_to_metres(ref):
    m = _first(ref, lambda m: m.units in ("cm", "mm", "in"), "in cm, mm or inches")
    factor = METRES[m.units]
    metric = m.convert(units="m")
    assert metric.units == "m"
    assert metric.height == pytest.approx(m.height * factor, rel=1e-3)
    ref.assert_close(metric.positions(range(min(m.frame_count, 100))), factor * m.positions(range(min(m.frame_count, 100))).astype(np.float64), factor * ref.tolerance(m), "in metres")
    back = metric.convert(units=m.units)
    assert back.height == pytest.approx(m.height, rel=1e-3)


def test_units_of_an_unknown_file_cannot_convert(ref):
    m = _first(ref, lambda m: m.units == "unknown", "of unknown units")
    with pytest.raises(ValueError):
        m.convert(units="m")


def _turned(positions, from_up):
    p = positions.astype(np.float64)
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    if from_up == "y":  # a quarter turn about +X: y goes to z
        return np.stack([x, -z, y], axis=-1)
    return np.stack([x, z, -y], axis=-1)


def _turnable(m):
    root = [kind for joint, kind in m.channels if joint == 0]
    rotations = [k for k in root if k.endswith("rotation")]
    positions = [k for k in root if k.endswith("position")]
    return len(rotations) == 3 and len(positions) in (0, 3) and (m.parents[1:] >= 0).all()


@pytest.mark.parametrize("source_up, target_up", [("y", "z"), ("z", "y")])
def test_up_axis(source_up, target_up, ref):
    y_up = _first(ref, lambda m: m.up_axis == "y" and _turnable(m), "y-up with a turnable root")
    if source_up == "y":
        m = y_up
    else:
        z_up = [ref.load(p) for p in ref.VALID if ref.load(p).up_axis == "z" and ref.load(p).frame_count >= 2]
        z_up = [m for m in z_up if _turnable(m)]
        m = z_up[0] if z_up else y_up.convert(up="z")
        assert m.up_axis == "z"
    turned = m.convert(up=target_up)
    assert turned.up_axis == target_up
    assert turned.height == pytest.approx(m.height, rel=1e-3)
    frames = range(min(m.frame_count, 100))
    ref.assert_close(turned.positions(frames), _turned(m.positions(frames), source_up), 10 * ref.tolerance(m), "turned")
    # Already up that way: nothing changes.
    same = m.convert(up=source_up)
    ref.assert_close(same.positions(frames), m.positions(frames), ref.tolerance(m), "unturned")


# Where each axis direction's figure has the original (y-up) height, as convert turns it:
# the display turn of each axis (kinema_core's UpAxis::y_up_from_file), inverted.
_HEIGHT_COMPONENT = {"x": (0, 1), "-x": (0, -1), "y": (1, 1), "-y": (1, -1), "z": (2, 1), "-z": (2, -1)}


@pytest.mark.parametrize("target_up", sorted(_HEIGHT_COMPONENT))
def test_up_axis_with_a_sign(target_up, ref):
    m = _first(ref, lambda m: m.up_axis == "y" and _turnable(m), "y-up with a turnable root")
    turned = m.convert(up=target_up)
    assert turned.up_axis == target_up
    assert turned.height == pytest.approx(m.height, rel=1e-3)
    frames = range(min(m.frame_count, 50))
    axis, sign = _HEIGHT_COMPONENT[target_up]
    original, moved = m.positions(frames), turned.positions(frames)
    # Heights come out along the axis asked for, with its sign; distances stay.
    np.testing.assert_allclose(sign * moved[..., axis], original[..., 1], atol=10 * ref.tolerance(m))
    np.testing.assert_allclose(
        np.linalg.norm(moved - moved[:, :1], axis=-1),
        np.linalg.norm(original - original[:, :1], axis=-1),
        atol=10 * ref.tolerance(m),
    )
    # And back again.
    back = turned.convert(up="y")
    ref.assert_close(back.positions(frames), original, 10 * ref.tolerance(m), "back to y")


@pytest.mark.parametrize("mode", ["add", "replace"])
def test_translation_rewrite(mode, ref):
    m = ref.load(ref.need_file("synthetic_add_deltas.bvh"))
    rewritten = m.convert(translation=mode)
    read_that_way = kinema.load(rewritten.to_bvh().encode(), translation=mode)
    ref.assert_close(read_that_way.positions(), m.positions(), ref.tolerance(m), f"rewritten for {mode}")


def test_rename(walk, ref):
    renamed = walk.convert(rename={"Hips": "Pelvis", "LeftArm": "L_Arm"})
    names = list(walk.names)
    names[names.index("Hips")] = "Pelvis"
    names[names.index("LeftArm")] = "L_Arm"
    assert renamed.names == names
    assert renamed.point_names[: len(names)] == names
    np.testing.assert_array_equal(renamed.values, walk.values)
    ref.assert_close(renamed.positions(), walk.positions(), ref.tolerance(walk), "renamed")


def test_converted_motions_save_and_reload(walk, ref, tmp_path):
    converted = walk.convert(trim=(0, 120), fps=60.0, scale=0.5)
    out = tmp_path / "converted.bvh"
    converted.save(out)
    back = kinema.load(str(out))
    np.testing.assert_array_equal(back.values, converted.values)
    ref.assert_close(back.positions(), converted.positions(), ref.tolerance(converted), "saved")


def test_bad_options_raise_value_error(walk):
    count = walk.frame_count
    bad = [
        {"trim": (50, 10)},
        {"trim": (0, count + 1)},
        {"trim": (count, count + 5)},
        {"fps": 0.0},
        {"fps": -30.0},
        {"fps": float("nan")},
        {"fps": 1e7},
        {"scale": 0.0},
        {"scale": -1.0},
        {"scale": float("inf")},
        {"units": "furlongs"},
        {"up": "w"},
        {"translation": "auto"},
        {"translation": "sideways"},
        {"rename": {"NoSuchJoint": "X"}},
        {"rename": {"Hips": walk.names[1]}},
        {"rename": {"Hips": ""}},
        {"rename": {"Hips": "two\nlines"}},
        {"scale": 2.0, "units": "m"},
    ]
    problems = []
    for options in bad:
        try:
            walk.convert(**options)
        except ValueError:
            pass
        except Exception as error:  # noqa: BLE001  reported below with its type
            problems.append(f"{options}: {type(error).__name__} instead of ValueError: {error}")
        else:
            problems.append(f"{options}: accepted")
    assert not problems, "\n".join(problems)


def test_a_negative_trim_is_a_value_error_too(walk):
    """Not an OverflowError from converting -5 to an unsigned index: a bad option like any."""
    with pytest.raises(ValueError):
        walk.convert(trim=(-5, 10))
