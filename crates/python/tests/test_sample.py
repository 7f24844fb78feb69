"""`Motion.sample(times)`: the frames at their own times, slerped rotations and lerped
translations between them, clamped to the clip."""

import numpy as np
import pytest

FILES = [
    "cmu_12_01_walk_crlf.bvh",
    "pybvh_bvh_example.bvh",
    "mixamo_freebvh_bvhpython.bvh",
    "lafan1_walk4_subject1.bvh",
    "perfume_A_test.bvh",
]
FRAMES = 300


@pytest.mark.parametrize("name", FILES)
def test_sample_at_frame_times_gives_the_frames(name, ref):
    m = ref.load(ref.need_file(name))
    n = min(m.frame_count, FRAMES)
    times = np.arange(n) * m.frame_time
    sampled = m.sample(times)
    assert sampled.dtype == np.float32 and sampled.flags.c_contiguous
    assert sampled.shape == (n, len(m.point_names), 3)
    ref.assert_close(sampled, m.positions(list(range(n))), ref.tolerance(m), "at frame times")
    # A plain list of floats works the same.
    ref.assert_close(m.sample(list(times[:3])), sampled[:3], 0.0, "list of times")


@pytest.mark.parametrize("name", FILES)
def test_sample_between_frames_slerps_rotations_and_lerps_translations(name, ref):
    m = ref.load(ref.need_file(name))
    n = min(m.frame_count, FRAMES)
    times = (np.arange(n - 1) + 0.5) * m.frame_time
    sampled = m.sample(times).astype(np.float64)

    # The reference: each joint's local rotation slerped halfway, its translation lerped, then FK.
    quat = m.local_rotations()[:n].astype(np.float64)
    translations = m.local_translations()[:n].astype(np.float64)
    halfway = ref.slerp(quat[:-1], quat[1:], 0.5)
    middle = 0.5 * (translations[:-1] + translations[1:])
    _, expected = ref.compose(m.parents, ref.quat_to_matrix(halfway), middle, *m.end_sites)
    ref.assert_close(sampled, expected, 2 * ref.tolerance(m), "halfway")

    # And plainly: near the mean of the two neighbours, much nearer than to either of them (for
    # most points: a joint that turns far in one frame bows away from the chord).
    positions = m.positions(list(range(n))).astype(np.float64)
    mean = 0.5 * (positions[:-1] + positions[1:])
    step = np.linalg.norm(positions[1:] - positions[:-1], axis=-1)
    off_mean = np.linalg.norm(sampled - mean, axis=-1)
    moving = step > 10 * ref.tolerance(m)
    assert moving.sum() > 100
    ratio = off_mean[moving] / step[moving]
    assert np.median(ratio) < 0.02
    assert np.percentile(ratio, 95) < 0.2


@pytest.mark.parametrize("name", FILES[:2])
def test_sample_clamps_to_the_clip(name, ref):
    m = ref.load(ref.need_file(name))
    last = m.frame_count - 1
    duration = last * m.frame_time
    sampled = m.sample(np.array([-1.0, -1e-6, duration, duration + 10.0]))
    every = m.positions([0, 0, last, last])
    ref.assert_close(sampled, every, ref.tolerance(m), "clamped")


def test_sample_of_an_empty_list(ref):
    m = ref.load(ref.need_file("cmu_12_01_walk_crlf.bvh"))
    assert m.sample(np.zeros(0)).shape == (0, len(m.point_names), 3)
