"""`Motion.positions()`: the same numbers as `kinema positions --format npy` and as an
independent NumPy FK, on every valid file; the frame selection it takes."""

import numpy as np
import pytest

import kinema


def _selected(m, frames):
    return m.positions() if frames is None else m.positions(frames)


def test_positions_match_the_cli(valid_path, ref, cli_valid):
    m = ref.load(valid_path)
    frames = ref.checked_frames(valid_path, m.frame_count)
    cli_positions, cli_names = cli_valid.positions(valid_path, frames)
    assert m.point_names == cli_names
    positions = _selected(m, frames)
    point_count = len(m.point_names)
    expected_frames = m.frame_count if frames is None else len(frames)
    assert positions.dtype == np.float32
    assert positions.flags.c_contiguous
    assert positions.shape == (expected_frames, point_count, 3)
    if m.frame_count == 0:
        # The CLI poses frame 0 of an empty motion (its rest pose); the API has no frames.
        return
    ref.assert_close(positions, cli_positions, ref.tolerance(m), f"{valid_path.name} vs CLI")


def test_positions_match_numpy_fk_with_replace(valid_path, ref):
    m = ref.load(valid_path, "replace")
    frames = ref.checked_frames(valid_path, m.frame_count)
    _, expected = ref.fk(m, "replace", frames)
    ref.assert_close(_selected(m, frames), expected, ref.tolerance(m), f"{valid_path.name} FK")


def test_positions_match_numpy_fk_with_the_rules_auto_chose(valid_path, ref, cli_valid):
    """Under "auto", each joint with position channels follows the rule `kinema info` reports."""
    m = ref.load(valid_path)
    chosen = cli_valid.info(valid_path)["translation"]
    rules = {name: "replace" for name in chosen["replace"]}
    rules.update({name: "add" for name in chosen["add"]})
    frames = ref.checked_frames(valid_path, m.frame_count)
    _, expected = ref.fk(m, rules, frames)
    ref.assert_close(_selected(m, frames), expected, ref.tolerance(m), f"{valid_path.name} FK")


@pytest.mark.parametrize("name", ["makehuman_tpose_mixed_3_6ch.bvh", "synthetic_add_deltas.bvh"])
def test_positions_match_numpy_fk_with_add(name, ref):
    path = ref.need_file(name)
    m = ref.load(path, "add")
    assert m.translation == "add"
    _, expected = ref.fk(m, "add")
    ref.assert_close(m.positions(), expected, ref.tolerance(m), f"{name} FK (add)")
    # And the two modes really differ on this file, so the test tells them apart.
    _, replaced = ref.fk(m, "replace")
    assert np.abs(replaced - expected).max() > 10 * ref.tolerance(m)


def test_frame_selection(ref):
    m = ref.load(ref.need_file("cmu_12_01_walk_crlf.bvh"))
    every = m.positions()
    count, points = every.shape[:2]

    one = m.positions(5)
    assert one.shape == (points, 3)
    np.testing.assert_array_equal(one, every[5])
    np.testing.assert_array_equal(m.positions(-1), every[-1])
    np.testing.assert_array_equal(m.positions(np.int64(7)), every[7])

    for frames in ([3, 1, 3], (0, count - 1), range(2, 6), np.array([0, 2, 4]), np.array([1, 9], dtype=np.int32)):
        picked = m.positions(frames)
        assert picked.shape == (len(frames), points, 3)
        assert picked.flags.c_contiguous
        np.testing.assert_array_equal(picked, every[np.asarray(list(frames))])
    assert m.positions([]).shape == (0, points, 3)

    for bad in (count, -count - 1, [0, count], [count + 100]):
        with pytest.raises(IndexError):
            m.positions(bad)
    with pytest.raises(IndexError):
        m.world_matrices([count])


def test_auto_adds_near_zero_channels_and_replaces_at_roots(ref):
    """A file whose non-root joints have position channels near zero (MakeHuman style): under
    "auto" the root's channels replace its OFFSET and the others' are added to theirs."""
    path = ref.need_file("synthetic_add_deltas.bvh")
    m = ref.load(path)
    rules = {name: ("replace" if parent < 0 else "add") for name, parent in zip(m.names, m.parents)}
    _, expected = ref.fk(m, rules)
    ref.assert_close(m.positions(), expected, ref.tolerance(m), "auto")
    tolerance = ref.tolerance(m)
    for mode in ("add", "replace"):
        other = kinema.load(str(path), translation=mode).positions()
        assert np.abs(other - m.positions()).max() > 10 * tolerance, f"auto differs from {mode}"
