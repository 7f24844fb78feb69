"""`kinema.load` and the arrays a Motion holds: shapes, dtypes, read-only values, the summary
numbers (agreeing with `kinema info --json`), and the data as the file's text spells it."""

import re

import numpy as np
import pytest

import kinema

UP_AXES = {"x", "-x", "y", "-y", "z", "-z"}
UNITS = {"m", "cm", "mm", "in", "unknown"}
CHANNEL_KINDS = {f"{axis}{kind}" for axis in "XYZ" for kind in ("position", "rotation")}


def test_version_is_a_string():
    assert isinstance(kinema.__version__, str) and kinema.__version__


def test_arrays_are_well_formed(valid_path, ref):
    m = ref.load(valid_path)
    names = m.names
    joint_count = len(names)
    assert joint_count > 0 and all(isinstance(n, str) and n for n in names)

    parents = m.parents
    assert isinstance(parents, np.ndarray) and parents.dtype == np.int32
    assert parents.shape == (joint_count,)
    assert parents[0] == -1
    for joint, parent in enumerate(parents):
        assert -1 <= parent < joint, f"joint {joint} has parent {parent}: parents come first"

    offsets = m.offsets
    assert offsets.dtype == np.float32 and offsets.shape == (joint_count, 3)
    assert offsets.flags.c_contiguous
    assert np.isfinite(offsets).all()

    end_parents, end_offsets = m.end_sites
    assert end_parents.dtype == np.int32 and end_offsets.dtype == np.float32
    end_count = end_parents.shape[0]
    assert end_parents.shape == (end_count,) and end_offsets.shape == (end_count, 3)
    assert ((end_parents >= 0) & (end_parents < joint_count)).all()

    point_names = m.point_names
    assert len(point_names) == joint_count + end_count
    assert point_names[:joint_count] == names
    for site, parent in enumerate(end_parents):
        assert point_names[joint_count + site].startswith(names[parent] + "_End")
    point_parents = m.point_parents
    assert point_parents.dtype == np.int32
    np.testing.assert_array_equal(point_parents, np.concatenate([parents, end_parents]))

    channels = m.channels
    values = m.values
    assert isinstance(channels, list)
    for joint, kind in channels:
        assert isinstance(joint, int) and 0 <= joint < joint_count
        assert kind in CHANNEL_KINDS
    joints_in_column_order = [joint for joint, _ in channels]
    assert joints_in_column_order == sorted(joints_in_column_order), "columns go joint by joint"

    assert isinstance(values, np.ndarray) and values.dtype == np.float32
    assert values.shape == (m.frame_count, len(channels))
    assert values.flags.c_contiguous
    assert not values.flags.writeable
    if values.size:
        with pytest.raises(ValueError):
            values[0, 0] = 1.0

    assert isinstance(m.frame_count, int) and len(m) == m.frame_count
    assert m.frame_time > 0
    assert m.fps == pytest.approx(1.0 / m.frame_time, rel=1e-9)
    assert m.up_axis in UP_AXES
    assert m.units in UNITS
    assert np.isfinite(m.height) and m.height >= 0
    assert m.translation == "auto"


def test_summary_matches_cli_info(valid_path, ref, cli_valid):
    m = ref.load(valid_path)
    info = cli_valid.info(valid_path)
    assert m.frame_count == info["frames"]
    assert m.frame_time == pytest.approx(info["frame_time"], rel=1e-12)
    assert m.fps == pytest.approx(info["fps"], rel=1e-9)
    assert len(m.names) == info["joints"]
    assert len(m.end_sites[0]) == info["end_sites"]
    assert len(m.channels) == info["channels"]
    assert m.up_axis == info["up_axis_guess"].lower()  # the CLI spells it "Y" / "Z"
    assert m.units == info["units_guess"]
    assert m.height == pytest.approx(info["height"], rel=1e-5, abs=1e-6)


def test_repr_and_len(ref):
    m = ref.load(ref.need_file("cmu_12_01_walk_crlf.bvh"))
    text = repr(m)
    assert "kinema" in text and "Motion" in text
    assert str(m.frame_count) in text and str(len(m.names)) in text
    assert " object at 0x" not in text
    assert len(m) == 524


def test_translation_modes_are_kept_and_checked(ref):
    path = ref.need_file("cmu_12_01_walk_crlf.bvh")
    for mode in ("auto", "replace", "add"):
        assert kinema.load(str(path), translation=mode).translation == mode
    with pytest.raises(ValueError):
        kinema.load(str(path), translation="sideways")


def test_path_like_and_str_paths_agree(ref):
    path = ref.need_file("pybvh_bvh_example.bvh")
    a = kinema.load(path)  # a pathlib.Path
    b = kinema.load(str(path))
    np.testing.assert_array_equal(a.values, b.values)
    assert a.names == b.names


def test_bytes_and_bytearray_load_like_the_file(ref):
    path = ref.need_file("cmu_12_01_walk_crlf.bvh")
    from_file = kinema.load(str(path))
    data = path.read_bytes()
    for source in (data, bytearray(data)):
        m = kinema.load(source)
        assert m.names == from_file.names
        np.testing.assert_array_equal(m.values, from_file.values)
        np.testing.assert_array_equal(m.positions(range(50)), from_file.positions(range(50)))


def test_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        kinema.load(str(tmp_path / "nowhere.bvh"))
    with pytest.raises(OSError):
        kinema.load(tmp_path / "nowhere.bvh")


# -- the data against the file's own text, read here without kinema ---------------------------


def _read_text(path):
    """Joint names, OFFSETs, (joint, channel) and the motion rows, read plainly from the text."""
    lines = path.read_text().replace("\r\n", "\n").replace("\r", "\n").split("\n")
    names, offsets, channels, end_offsets = [], [], [], []
    stack, in_end_site = [], False
    row = 0
    for row, line in enumerate(lines):
        tokens = line.split()
        if not tokens:
            continue
        head = tokens[0]
        if head in ("ROOT", "JOINT"):
            names.append(re.sub(r"^\s*(ROOT|JOINT)\s+", "", line).strip())
            stack.append(len(names) - 1)
        elif head == "End":
            in_end_site = True
        elif head == "OFFSET":
            (end_offsets if in_end_site else offsets).append([float(t) for t in tokens[1:4]])
        elif head == "CHANNELS":
            channels.extend((stack[-1], kind) for kind in tokens[2:])
        elif head == "}":
            if in_end_site:
                in_end_site = False
            else:
                stack.pop()
        elif head == "Frame" and tokens[1] == "Time:":
            break
    rows = [list(map(float, line.split())) for line in lines[row + 1 :] if line.strip()]
    return names, np.array(offsets), channels, np.array(end_offsets), np.array(rows)


@pytest.mark.parametrize(
    "name",
    [
        "cmu_12_01_walk_crlf.bvh",
        "bvhtoolbox_walk01_sci_notation.bvh",
        "pybvh_rotation_first_root.bvh",
        "fairmotion_pfnn_hierarchy.bvh",
        "synthetic_add_deltas.bvh",
    ],
)
def test_arrays_hold_what_the_text_says(name, ref):
    path = ref.need_file(name)
    names, offsets, channels, end_offsets, rows = _read_text(path)
    m = ref.load(path)
    assert m.names == names
    # Read here through float64, so a value may round one f32 step apart, never more.
    np.testing.assert_array_max_ulp(m.offsets, offsets.astype(np.float32), maxulp=1)
    np.testing.assert_array_max_ulp(m.end_sites[1], end_offsets.astype(np.float32), maxulp=1)
    assert m.channels == channels
    assert m.values.shape == rows.shape
    np.testing.assert_array_max_ulp(m.values, rows.astype(np.float32), maxulp=1)
