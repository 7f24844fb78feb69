"""FBX through `kinema.load`: every file of ../shared/fbx opens (by path and from its bytes)
with its takes named and its first take read; `take=` picks another by name or by index; the
positions are the CLI's; a broken file raises a ValueError that names it and says what ufbx
found, and the interpreter goes on."""

import json

import numpy as np
import pytest

import kinema


def _fbx_files(ref):
    if ref.SHARED is None:
        pytest.skip("../shared/fbx is not here")
    return sorted((ref.SHARED / "fbx").glob("*.fbx"))


def test_every_fbx_file_opens_with_its_takes(ref):
    files = _fbx_files(ref)
    assert len(files) == 14
    for path in files:
        motion = kinema.load(path)
        assert motion.frame_count >= 1, path.name
        assert motion.takes, path.name
        assert motion.take == motion.takes[0]
        from_bytes = kinema.load(path.read_bytes())
        assert from_bytes.names == motion.names
        assert from_bytes.frame_count == motion.frame_count


def test_take_picks_by_name_or_index(ref):
    if ref.SHARED is None:
        pytest.skip("../shared/fbx is not here")
    path = ref.SHARED / "fbx" / "quaternius_blender279_male_casual_skin_multianim_7400_binary.fbx"
    first = kinema.load(path)
    assert len(first.takes) == 11
    run = kinema.load(path, take="HumanArmature|Man_Run")
    by_index = kinema.load(path, take=5)
    assert run.take == by_index.take == "HumanArmature|Man_Run"
    np.testing.assert_array_equal(run.positions(), by_index.positions())
    assert run.frame_count != first.frame_count
    with pytest.raises(ValueError, match=r"no take \"Man_Fly\": the file's takes are 0 "):
        kinema.load(path, take="Man_Fly")
    with pytest.raises(ValueError, match="take: expected"):
        kinema.load(path, take=2.5)


def test_positions_are_the_clis(ref, cli, tmp_path):
    if ref.SHARED is None:
        pytest.skip("../shared/fbx is not here")
    path = ref.SHARED / "fbx" / "ufbx_maya2023_kenney_character_skin_anim_7700_binary.fbx"
    motion = kinema.load(path)
    done = cli.run("positions", path, "--frame", "10", "--format", "json")
    assert done.returncode == 0, done.stderr
    frame = json.loads(done.stdout)["frames"][0]["positions"]
    np.testing.assert_allclose(motion.positions([10])[0], np.array(frame), atol=1e-3)


def test_a_broken_fbx_raises_with_its_path(ref, tmp_path):
    if ref.SHARED is None:
        pytest.skip("../shared/fbx is not here")
    whole = (ref.SHARED / "fbx" / "ufbx_max2020_transformed_skin_anim_7500_binary.fbx").read_bytes()
    cut = tmp_path / "cut.fbx"
    cut.write_bytes(whole[: len(whole) // 2])
    with pytest.raises(ValueError) as raised:
        kinema.load(cut)
    assert str(raised.value).startswith(f"{cut}: error: not a readable FBX file: ")
    assert not isinstance(raised.value, kinema.ParseError)
    # The interpreter goes on, and reads a good file next.
    assert kinema.load(ref.SHARED / "fbx" / "ufbx_max2020_transformed_skin_anim_7500_binary.fbx").frame_count > 0
