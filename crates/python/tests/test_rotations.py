"""World matrices, local rotations in every kind, local translations: each agrees with the
others, with `positions()` and with rotations rebuilt here from the channels."""

import numpy as np
import pytest

# The NumPy side of these checks looks at this many frames of each file at most.
FRAMES = 300
EULER_ORDERS = ["zyx", "xyz", "zxy", "yxz", "xzy", "yzx"]


def _head(m):
    return min(m.frame_count, FRAMES)


def test_world_matrices_agree_with_positions_and_numpy_fk(valid_path, ref):
    m = ref.load(valid_path, "replace")
    frames = list(range(_head(m)))
    world = m.world_matrices(frames)
    joint_count = len(m.names)
    assert world.dtype == np.float32 and world.flags.c_contiguous
    assert world.shape == (len(frames), joint_count, 4, 4)
    if not frames:
        return
    tolerance = ref.tolerance(m)
    ref.assert_close(world[..., :3, 3], m.positions(frames)[:, :joint_count], tolerance, "translation column")
    np.testing.assert_array_equal(world[..., 3, :], np.broadcast_to([0, 0, 0, 1], world[..., 3, :].shape))
    rotation = world[..., :3, :3].astype(np.float64)
    ref.assert_close(rotation @ np.swapaxes(rotation, -1, -2), np.broadcast_to(np.eye(3), rotation.shape), 1e-4, "orthonormal")
    expected, _ = ref.fk(m, "replace", frames)
    ref.assert_close(rotation, expected[..., :3, :3], 1e-4, "world rotation")
    ref.assert_close(world[..., :3, 3], expected[..., :3, 3], tolerance, "world translation")
    # Everything, when no frames are given.
    if m.frame_count <= FRAMES:
        np.testing.assert_array_equal(m.world_matrices(), world)


def test_local_rotations_in_every_kind_agree(valid_path, ref):
    m = ref.load(valid_path)
    n = _head(m)
    joint_count = len(m.names)
    quat = m.local_rotations()
    assert quat.dtype == np.float32 and quat.flags.c_contiguous
    assert quat.shape == (m.frame_count, joint_count, 4)
    np.testing.assert_array_equal(quat, m.local_rotations("quat"))
    quat = quat[:n].astype(np.float64)
    ref.assert_close(np.linalg.norm(quat, axis=-1), np.ones(quat.shape[:2]), 1e-5, "unit quaternions")

    matrix = m.local_rotations("matrix")
    assert matrix.dtype == np.float32 and matrix.shape == (m.frame_count, joint_count, 3, 3)
    matrix = matrix[:n].astype(np.float64)
    ref.assert_close(ref.quat_to_matrix(quat), matrix, 1e-5, "quat vs matrix")

    # The rotations rebuilt from the channels, in CHANNELS order.
    from_channels, _ = ref.local_transforms(m, "replace", range(n))
    ref.assert_close(matrix, from_channels, 1e-5, "matrix vs the channels")

    six = m.local_rotations("6d")
    assert six.dtype == np.float32 and six.shape == (m.frame_count, joint_count, 6)
    columns = np.concatenate([matrix[..., :, 0], matrix[..., :, 1]], axis=-1)
    ref.assert_close(six[:n], columns, 1e-5, "6d = first two columns")

    for order in EULER_ORDERS:
        euler = m.local_rotations("euler", order=order)
        assert euler.dtype == np.float32 and euler.shape == (m.frame_count, joint_count, 3)
        ref.assert_close(ref.euler_to_matrix(euler[:n], order), matrix, 1e-4, f"euler {order}")


def test_local_rotations_reject_unknown_kinds_and_orders(ref):
    m = ref.load(ref.need_file("cmu_12_01_walk_crlf.bvh"))
    for kwargs in ({"kind": "axisangle"}, {"kind": "euler", "order": "zzx"}, {"kind": "euler", "order": "ab"}):
        with pytest.raises(ValueError):
            m.local_rotations(**kwargs)


def test_euler_angles_are_continuous(cmu_path, ref):
    m = ref.load(cmu_path)
    for order in ("zyx", "zxy"):
        euler = m.local_rotations("euler", order=order).astype(np.float64)
        if m.frame_count > 1:
            jump = np.abs(np.diff(euler, axis=0))
            worst = np.unravel_index(np.argmax(jump), jump.shape)
            assert jump[worst] < 180.0, f"{order}: {jump[worst]:.1f}° between frames at {worst}"


def test_euler_in_the_files_order_gives_back_its_channels(ref):
    """A file with ZYX everywhere: Euler "zyx" equals the channel values modulo 360° (where the
    file keeps its middle angle off ±90°, so that the triple is unique)."""
    path = ref.need_file("cmu_12_01_walk_crlf.bvh")
    m = ref.load(path)
    euler = m.local_rotations("euler", order="zyx").astype(np.float64)
    values = m.values.astype(np.float64)
    compared = 0
    for joint in range(len(m.names)):
        columns = [c for c, (j, kind) in enumerate(m.channels) if j == joint and kind.endswith("rotation")]
        kinds = [m.channels[c][1][0] for c in columns]
        if kinds != ["Z", "Y", "X"] or np.abs(values[:, columns[1]]).max() >= 85.0:
            continue
        difference = (euler[:, joint] - values[:, columns] + 180.0) % 360.0 - 180.0
        ref.assert_close(difference, np.zeros_like(difference), 2e-3, f"joint {m.names[joint]}")
        compared += 1
    assert compared > 10


def test_local_translations_recompose_positions(valid_path, ref):
    m = ref.load(valid_path)
    n = _head(m)
    translations = m.local_translations()
    joint_count = len(m.names)
    assert translations.dtype == np.float32 and translations.shape == (m.frame_count, joint_count, 3)
    has_position = {joint for joint, kind in m.channels if kind.endswith("position")}
    for joint in range(joint_count):
        if joint not in has_position and m.frame_count:
            np.testing.assert_array_equal(
                translations[:, joint], np.broadcast_to(m.offsets[joint], (m.frame_count, 3))
            )
    rotations = m.local_rotations("matrix")[:n].astype(np.float64)
    _, points = ref.compose(m.parents, rotations, translations[:n].astype(np.float64), *m.end_sites)
    ref.assert_close(points, m.positions(list(range(n))), ref.tolerance(m), "recomposed")


def test_local_translations_follow_the_mode(ref):
    path = ref.need_file("synthetic_add_deltas.bvh")
    for mode in ("replace", "add"):
        m = ref.load(path, mode)
        _, expected = ref.local_transforms(m, mode)
        ref.assert_close(m.local_translations(), expected, 1e-5, mode)
