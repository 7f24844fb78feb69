"""Pickling, `load_dir` over a folder with a broken file in it, and threads sharing motions."""

import os
import pickle
import shutil
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import kinema


def _assert_same_motion(a, b):
    assert a.names == b.names
    assert a.point_names == b.point_names
    assert a.channels == b.channels
    assert a.translation == b.translation
    assert a.frame_time == b.frame_time
    np.testing.assert_array_equal(a.values, b.values)
    np.testing.assert_array_equal(a.offsets, b.offsets)
    np.testing.assert_array_equal(a.positions(), b.positions())


@pytest.mark.parametrize("name", ["cmu_12_01_walk_crlf.bvh", "synthetic_add_deltas.bvh", "bvhio_bar_truncated.bvh"])
@pytest.mark.parametrize("mode", ["auto", "add"])
def test_pickle_round_trip(name, mode, ref):
    m = ref.load(ref.need_file(name), mode)
    for protocol in (2, pickle.HIGHEST_PROTOCOL):
        back = pickle.loads(pickle.dumps(m, protocol=protocol))
        assert isinstance(back, kinema.Motion)
        _assert_same_motion(back, m)


def test_pickle_of_made_and_converted_motions(ref):
    m = ref.load(ref.need_file("cmu_12_01_walk_crlf.bvh"))
    made = kinema.Motion.from_arrays(m.names, m.parents, m.offsets, m.local_rotations()[:30], m.positions(range(30))[:, 0])
    _assert_same_motion(pickle.loads(pickle.dumps(made)), made)
    trimmed = m.convert(trim=(0, 30))
    _assert_same_motion(pickle.loads(pickle.dumps(trimmed)), trimmed)


# -- load_dir ---------------------------------------------------------------------------------


@pytest.fixture()
def folder(tmp_path, ref):
    good_a = ref.need_file("cmu_12_01_walk_crlf.bvh")
    good_b = ref.need_file("pybvh_bvh_example.bvh")
    broken = ref.need_file("bvhio_a_motion_only.bvh")
    (tmp_path / "nested" / "deeper").mkdir(parents=True)
    shutil.copy(good_a, tmp_path / "walk.bvh")
    shutil.copy(good_b, tmp_path / "nested" / "deeper" / "example.bvh")
    shutil.copy(broken, tmp_path / "nested" / "broken.bvh")
    (tmp_path / "notes.txt").write_text("not motion")
    return tmp_path, {
        "walk.bvh": good_a,
        os.path.join("nested", "deeper", "example.bvh"): good_b,
        os.path.join("nested", "broken.bvh"): None,
    }


def _resolve(key, root: Path) -> Path:
    path = Path(key)
    return (path if path.is_absolute() else root / path).resolve()


def test_load_dir_returns_motions_and_parse_errors(folder):
    root, expected = folder
    result = kinema.load_dir(str(root))
    assert isinstance(result, dict)
    keys = list(result)
    assert all(isinstance(key, str) for key in keys)
    assert keys == sorted(keys), "sorted by path"
    found = {_resolve(key, root): value for key, value in result.items()}
    assert set(found) == {(root / relative).resolve() for relative in expected}
    for relative, original in expected.items():
        value = found[(root / relative).resolve()]
        if original is None:
            assert isinstance(value, kinema.ParseError)
            assert (value.line, value.column) == (1, 1)
        else:
            assert isinstance(value, kinema.Motion)
            direct = kinema.load(str(original))
            np.testing.assert_array_equal(value.values, direct.values)
            np.testing.assert_array_equal(value.positions(), direct.positions())


def test_load_dir_is_the_same_with_any_worker_count(folder):
    root, _ = folder
    results = [kinema.load_dir(root, workers=workers) for workers in (None, 1, 2, 8)]
    first = results[0]
    for other in results[1:]:
        assert list(other) == list(first)
        for key, value in first.items():
            if isinstance(value, kinema.Motion):
                np.testing.assert_array_equal(other[key].positions(), value.positions())
            else:
                assert str(other[key]) == str(value)


def test_load_dir_passes_the_translation_mode(folder):
    root, _ = folder
    for value in kinema.load_dir(root, translation="replace").values():
        if isinstance(value, kinema.Motion):
            assert value.translation == "replace"
    with pytest.raises(ValueError):
        kinema.load_dir(root, translation="sideways")


def test_load_dir_of_an_empty_or_missing_folder(tmp_path):
    assert kinema.load_dir(tmp_path) == {}
    with pytest.raises(OSError):
        kinema.load_dir(tmp_path / "missing")


# -- threads ----------------------------------------------------------------------------------


def test_threads_computing_positions_of_one_motion_agree(ref):
    path = ref.find_file("lafan1_walk4_subject1.bvh") or ref.need_file("cmu_12_01_walk_crlf.bvh")
    m = ref.load(path)
    expected = m.positions()
    with ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(lambda _: m.positions(), range(8)))
    for result in results:
        np.testing.assert_array_equal(result, expected)


def test_threads_mixing_calls_and_loads_agree(ref):
    names = ["cmu_12_01_walk_crlf.bvh", "pybvh_bvh_example.bvh", "bvhtoolbox_walk01_sci_notation.bvh", "fairmotion_sinusoidal.bvh"]
    paths = [ref.need_file(name) for name in names]
    serial = [kinema.load(str(p)) for p in paths]
    expected = [(m.positions(), m.local_rotations(), m.sample(np.linspace(0, 1, 7))) for m in serial]

    def work(index):
        m = kinema.load(str(paths[index % len(paths)]))
        return index % len(paths), (m.positions(), m.local_rotations(), m.sample(np.linspace(0, 1, 7)))

    with ThreadPoolExecutor(max_workers=4) as pool:
        for index, arrays in pool.map(work, range(16)):
            for got, want in zip(arrays, expected[index]):
                np.testing.assert_array_equal(got, want)


def test_load_dir_follows_a_link_loop_once(tmp_path, ref):
    """A folder linked back into itself (as `kinema DIR` meets them) is read once, not forever."""
    source = ref.need_file("bvh_anim_test_simple.bvh")
    inner = tmp_path / "a"
    inner.mkdir()
    shutil.copy(source, inner / "walk.bvh")
    os.symlink("..", inner / "up")
    result = kinema.load_dir(tmp_path)
    assert list(result) == [str(inner / "walk.bvh")]
    assert isinstance(result[str(inner / "walk.bvh")], kinema.Motion)
