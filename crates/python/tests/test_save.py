"""`save` / `to_bvh` write BVH text that reads back to the same data (bit for bit: the writer
uses shortest round-trip numbers) and the same positions, on every valid file."""

import numpy as np

import kinema


def test_save_and_load_round_trip(valid_path, ref, tmp_path):
    m = ref.load(valid_path)
    out = tmp_path / valid_path.name
    assert m.save(out) is None
    text = out.read_text()
    assert text == m.to_bvh()
    back = kinema.load(str(out))

    assert back.names == m.names
    assert back.point_names == m.point_names
    assert back.channels == m.channels
    np.testing.assert_array_equal(back.parents, m.parents)
    np.testing.assert_array_equal(back.offsets, m.offsets)
    for got, want in zip(back.end_sites, m.end_sites):
        np.testing.assert_array_equal(got, want)
    assert back.frame_count == m.frame_count
    assert back.frame_time == m.frame_time
    np.testing.assert_array_equal(back.values, m.values)

    frames = ref.checked_frames(valid_path, m.frame_count)
    frames = list(range(m.frame_count)) if frames is None else frames
    ref.assert_close(back.positions(frames), m.positions(frames), ref.tolerance(m), "positions after save")

    # What the writer wrote is a fixed point: written again, the same text.
    assert back.to_bvh() == text


def test_save_takes_str_paths_and_overwrites(ref, tmp_path):
    m = ref.load(ref.need_file("pybvh_bvh_example.bvh"))
    out = tmp_path / "out.bvh"
    out.write_text("not a bvh file")
    m.save(str(out))
    assert out.read_text() == m.to_bvh()


def test_to_bvh_text_loads_as_bytes(ref):
    m = ref.load(ref.need_file("cmu_12_01_walk_crlf.bvh"))
    back = kinema.load(m.to_bvh().encode())
    np.testing.assert_array_equal(back.values, m.values)
    ref.assert_close(back.positions(), m.positions(), ref.tolerance(m), "from to_bvh() bytes")


def test_translation_mode_is_carried_by_the_motion_not_the_text(ref, tmp_path):
    path = ref.need_file("synthetic_add_deltas.bvh")
    added = ref.load(path, "add")
    out = tmp_path / "added.bvh"
    added.save(out)
    np.testing.assert_array_equal(kinema.load(str(out), translation="add").positions(), added.positions())
