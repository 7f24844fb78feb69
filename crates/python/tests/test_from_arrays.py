"""`Motion.from_arrays`: a motion made from a real file's rotations and root path poses as the
file does, before and after save/load; bad input is refused with a ValueError that names the
argument."""

import numpy as np
import pytest

import kinema

SOURCE = "cmu_12_01_walk_crlf.bvh"  # one root with 6 channels, the rest rotations only


@pytest.fixture(scope="module")
def source(ref):
    m = ref.load(ref.need_file(SOURCE))
    assert all(kind.endswith("rotation") for joint, kind in m.channels if joint != 0)
    return m


def _arguments(m, **changes):
    arguments = dict(
        names=m.names,
        parents=m.parents,
        offsets=m.offsets,
        rotations=m.local_rotations(),
        root_positions=m.positions()[:, 0],
        fps=m.fps,
        end_sites=m.end_sites,
    )
    arguments.update(changes)
    return arguments


def _expected_channels(m, order):
    channels = []
    for joint, parent in enumerate(m.parents):
        if parent < 0:
            channels += [(joint, f"{axis}position") for axis in "XYZ"]
        channels += [(joint, f"{axis.upper()}rotation") for axis in order]
    return channels


def _check_round_trip(made, m, ref, tmp_path):
    assert made.names == m.names
    assert made.point_names == m.point_names
    assert made.frame_count == m.frame_count
    assert made.fps == pytest.approx(m.fps, rel=1e-9)
    ref.assert_close(made.positions(), m.positions(), ref.tolerance(m), "from_arrays positions")
    out = tmp_path / "made.bvh"
    made.save(out)
    back = kinema.load(str(out))
    assert back.channels == made.channels
    np.testing.assert_array_equal(back.values, made.values)
    ref.assert_close(back.positions(), m.positions(), ref.tolerance(m), "saved and loaded")


def test_from_quaternions(source, ref, tmp_path):
    made = kinema.Motion.from_arrays(**_arguments(source))
    assert isinstance(made, kinema.Motion)
    assert made.channels == _expected_channels(source, "zyx")
    _check_round_trip(made, source, ref, tmp_path)


@pytest.mark.parametrize("order", ["zyx", "xyz", "yxz", "zxy"])
def test_from_euler_angles(order, source, ref, tmp_path):
    euler = source.local_rotations("euler", order=order)
    made = kinema.Motion.from_arrays(
        **_arguments(source, rotations=euler), rotation_kind="euler", euler_order=order
    )
    assert made.channels == _expected_channels(source, order)
    _check_round_trip(made, source, ref, tmp_path)


def test_from_arrays_with_positional_arguments_and_plain_lists(source, ref):
    quat = source.local_rotations()[:20].astype(np.float64)
    made = kinema.Motion.from_arrays(
        list(source.names),
        [int(p) for p in source.parents],
        source.offsets.astype(np.float64).tolist(),
        quat,
        source.positions(range(20))[:, 0].astype(np.float64),
        source.fps,
    )
    ref.assert_close(made.positions()[:, : len(source.names)], source.positions(range(20))[:, : len(source.names)], ref.tolerance(source), "lists and float64")


def test_defaults(source, ref):
    quat = source.local_rotations()[:10]
    made = kinema.Motion.from_arrays(source.names, source.parents, source.offsets, quat)
    assert made.fps == pytest.approx(30.0)
    assert made.frame_count == 10
    assert made.point_names == source.names, "no End Sites unless given"
    # Without root_positions the root stays at its OFFSET.
    np.testing.assert_allclose(made.positions()[:, 0], np.broadcast_to(source.offsets[0], (10, 3)), atol=1e-6)
    # The pose below the root is the file's, moved with the root.
    expected = source.positions(range(10))[:, : len(source.names)]
    expected = expected - expected[:, :1] + source.offsets[0]
    ref.assert_close(made.positions(), expected, ref.tolerance(source), "rooted at OFFSET")


def _bad_cases(m):
    frame_count, joint_count = m.frame_count, len(m.names)
    quat = m.local_rotations()
    root = m.positions()[:, 0]
    nan_quat = quat.copy()
    nan_quat[3, 2, 1] = np.nan
    nan_root = root.copy()
    nan_root[4, 1] = np.nan
    nan_offsets = m.offsets.copy()
    nan_offsets[1, 0] = np.nan
    forward = m.parents.copy()
    forward[2] = 5
    end_parents, end_offsets = m.end_sites
    return [
        ("rotations", {"rotations": quat[..., :3].copy()}, {}),
        ("rotations", {"rotations": np.concatenate([quat, quat[..., :1]], axis=-1)}, {}),
        ("rotations", {"rotations": quat[:, 1:]}, {}),
        ("rotations", {"rotations": quat.reshape(frame_count, -1)}, {}),
        ("rotations", {"rotations": quat}, {"rotation_kind": "euler"}),
        ("rotations", {"rotations": nan_quat}, {}),
        ("rotations", {"rotations": np.full(quat.shape, "x")}, {}),
        ("offsets", {"offsets": m.offsets[:, :2].copy()}, {}),
        ("offsets", {"offsets": m.offsets[1:]}, {}),
        ("offsets", {"offsets": nan_offsets}, {}),
        ("parents", {"parents": m.parents[1:]}, {}),
        ("parents", {"parents": forward}, {}),
        ("parents", {"parents": np.array([str(p) for p in m.parents])}, {}),
        ("parents", {"parents": ["a"] * joint_count}, {}),
        ("root_positions", {"root_positions": root[:, :2].copy()}, {}),
        ("root_positions", {"root_positions": root[1:]}, {}),
        ("root_positions", {"root_positions": nan_root}, {}),
        ("root_positions", {"root_positions": np.full(root.shape, "1")}, {}),
        ("fps", {"fps": 0.0}, {}),
        ("fps", {"fps": -30.0}, {}),
        ("fps", {"fps": float("nan")}, {}),
        ("rotation_kind", {}, {"rotation_kind": "axis-angle"}),
        ("euler_order", {"rotations": m.local_rotations("euler")}, {"rotation_kind": "euler", "euler_order": "xxz"}),
        ("end_sites", {"end_sites": (end_parents, end_offsets[:, :2].copy())}, {}),
        ("end_sites", {"end_sites": (end_parents + joint_count, end_offsets)}, {}),
        ("end_sites", {"end_sites": (end_parents[1:], end_offsets)}, {}),
    ]


def test_bad_input_raises_value_error_naming_the_argument(source):
    problems = []
    for argument, changes, extra in _bad_cases(source):
        case = f"{argument} ({', '.join(changes) or 'defaults'}, {extra or 'no options'})"
        try:
            kinema.Motion.from_arrays(**_arguments(source, **changes), **extra)
        except ValueError as error:
            if argument not in str(error):
                problems.append(f"{case}: the message does not name {argument!r}: {error}")
        except Exception as error:  # noqa: BLE001  reported below with its type
            problems.append(f"{case}: {type(error).__name__} instead of ValueError: {error}")
        else:
            problems.append(f"{case}: accepted")
    assert not problems, "\n".join(problems)


def test_names_and_parents_of_different_lengths(source):
    with pytest.raises(ValueError) as raised:
        kinema.Motion.from_arrays(**_arguments(source, names=source.names + ["Extra"]))
    assert "names" in str(raised.value) or "parents" in str(raised.value)


def test_names_that_are_not_strings(source):
    """Numbers for names: refused like any bad argument (ValueError) and named."""
    with pytest.raises(ValueError) as raised:
        kinema.Motion.from_arrays(**_arguments(source, names=list(range(len(source.names)))))
    assert "names" in str(raised.value)
