"""Broken files raise `kinema.ParseError` at the line and column `kinema check` names, with its
message; lenient files load with `kinema.ParseWarning`s that say what `kinema check` says."""

import pickle
import re
import warnings

import pytest

import kinema

ERROR_LINE = re.compile(r"^(?P<path>.*):(?P<line>\d+):(?P<column>\d+): error: (?P<message>.+)$")


def _load_recording(source, **kwargs):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        motion = kinema.load(source, **kwargs)
    return motion, [w for w in caught if issubclass(w.category, kinema.ParseWarning)]


def test_the_exception_classes():
    assert issubclass(kinema.ParseError, ValueError)
    assert issubclass(kinema.ParseWarning, UserWarning)


def test_listed_broken_files_fail_or_warn_as_the_cli_says(listed_broken_path, ref, cli):
    path = listed_broken_path
    code, lines = cli.check(path)
    assert code in (0, 1), lines
    if code == 1:
        errors = [line for line in lines if ": error: " in line]
        assert len(errors) == 1, lines
        where = ERROR_LINE.match(errors[0])
        assert where, errors[0]
        with pytest.raises(kinema.ParseError) as raised:
            kinema.load(str(path))
        error = raised.value
        assert isinstance(error, ValueError)
        assert (error.line, error.column) == (int(where["line"]), int(where["column"]))
        assert isinstance(error.line, int) and isinstance(error.column, int)
        assert error.path == str(path)
        assert str(error) == errors[0]

        with pytest.raises(kinema.ParseError) as from_bytes:
            kinema.load(path.read_bytes())
        assert (from_bytes.value.line, from_bytes.value.column) == (error.line, error.column)
        assert from_bytes.value.path is None
        assert str(from_bytes.value) == f"<bytes>:{error.line}:{error.column}: error: {where['message']}"
    else:
        # Read leniently: the same warnings as the CLI and the same positions.
        m, caught = _load_recording(str(path))
        assert [str(w.message) for w in caught] == [line for line in lines if ": warning: " in line]
        frames = ref.checked_frames(path, m.frame_count)
        cli_positions, cli_names = cli.positions(path, frames)
        assert m.point_names == cli_names
        if m.frame_count:
            positions = m.positions() if frames is None else m.positions(frames)
            ref.assert_close(positions, cli_positions, ref.tolerance(m), f"{path.name} vs CLI")


@pytest.mark.parametrize(
    "name, line, column",
    [
        ("bvhio_a_motion_only.bvh", 1, 1),
        ("fairmotion_01_01_merge_conflict.bvh", 2939, 1),
        ("wojtek_sword_attack_annotated.bvh", 2, 1),
    ],
)
def test_known_error_places(name, line, column, ref):
    path = ref.need_file(name)
    with pytest.raises(kinema.ParseError) as raised:
        kinema.load(str(path))
    assert (raised.value.line, raised.value.column) == (line, column)
    assert str(raised.value).startswith(f"{path}:{line}:{column}: error: ")
    if name == "bvhio_a_motion_only.bvh":
        assert "expected `HIERARCHY`" in str(raised.value)


def test_bytes_that_are_not_bvh():
    with pytest.raises(kinema.ParseError) as raised:
        kinema.load(b"garbage")
    assert (raised.value.line, raised.value.column) == (1, 1)
    assert raised.value.path is None
    assert str(raised.value).startswith("<bytes>:1:1: error: ")
    with pytest.raises(kinema.ParseError):
        kinema.load(b"")
    with pytest.raises(kinema.ParseError) as motion_only:
        kinema.load(bytearray(b"MOTION\nFrames: 1\nFrame Time: 0.1\n0\n"))
    assert (motion_only.value.line, motion_only.value.column) == (1, 1)


def test_parse_errors_pickle(ref):
    path = ref.need_file("bvhio_a_motion_only.bvh")
    with pytest.raises(kinema.ParseError) as raised:
        kinema.load(str(path))
    back = pickle.loads(pickle.dumps(raised.value))
    assert type(back) is kinema.ParseError
    assert (back.line, back.column, back.path, str(back)) == (
        raised.value.line,
        raised.value.column,
        raised.value.path,
        str(raised.value),
    )


def test_valid_files_warn_exactly_as_the_cli_says(valid_path, cli_valid):
    _, caught = _load_recording(str(valid_path))
    code, lines = cli_valid.check(valid_path)
    assert code == 0, lines
    assert [str(w.message) for w in caught] == [line for line in lines if ": warning: " in line]


def test_truncated_motion_warns(ref):
    path = ref.need_file("bvhio_bar_truncated.bvh")
    with pytest.warns(kinema.ParseWarning) as caught:
        m = kinema.load(str(path))
    messages = [str(w.message) for w in caught if issubclass(w.category, kinema.ParseWarning)]
    assert messages and all(message.startswith(f"{path}:") and ": warning: " in message for message in messages)
    assert isinstance(m, kinema.Motion)
    # From bytes the place is "<bytes>".
    with pytest.warns(kinema.ParseWarning) as from_bytes:
        kinema.load(path.read_bytes())
    assert all(str(w.message).startswith("<bytes>:") for w in from_bytes)
    # Warnings made errors by the filter stop the load.
    with warnings.catch_warnings():
        warnings.simplefilter("error", kinema.ParseWarning)
        with pytest.raises(kinema.ParseWarning):
            kinema.load(str(path))
