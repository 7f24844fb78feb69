"""`kinema.load` opens every format Kinema reads through the one import seam
(`kinema_core::import`), told by content: a glTF the CLI wrote from a real BVH comes back with
the BVH's joints and positions (in the BVH's own units, which the file records), from its path
and from its bytes, whatever its name; a file of no format Kinema reads raises one message
that lists what it reads."""

import numpy as np
import pytest

import kinema

WALK = "cmu_12_01_walk_crlf.bvh"


@pytest.fixture(scope="module")
def walk_glb(ref, cli, tmp_path_factory):
    source = ref.need_file(WALK)
    out = tmp_path_factory.mktemp("import") / "walk.glb"
    done = cli.run("convert", source, "-o", out)
    assert done.returncode == 0, done.stderr
    return source, out


def _same_motion(bvh, back, ref):
    assert back.names == bvh.names
    assert back.frame_count == bvh.frame_count
    assert back.frame_time == pytest.approx(bvh.frame_time)
    frames = list(range(0, bvh.frame_count, 7))
    ref.assert_close(
        back.positions(frames),
        bvh.positions(frames),
        atol=ref.tolerance(bvh),
        what="glTF back against its BVH",
    )


def test_a_gltf_opens_from_its_path(walk_glb, ref):
    source, glb = walk_glb
    _same_motion(kinema.load(source), kinema.load(glb), ref)


def test_a_gltf_opens_from_its_bytes(walk_glb, ref):
    source, glb = walk_glb
    _same_motion(kinema.load(source), kinema.load(glb.read_bytes()), ref)


def test_the_content_decides_not_the_name(walk_glb, ref, tmp_path):
    source, glb = walk_glb
    renamed = tmp_path / "walk.data"
    renamed.write_bytes(glb.read_bytes())
    _same_motion(kinema.load(source), kinema.load(renamed), ref)
    bvh_as_text = tmp_path / "walk.txt"
    bvh_as_text.write_bytes(source.read_bytes())
    assert kinema.load(bvh_as_text).names == kinema.load(source).names


def test_an_unknown_format_lists_what_kinema_reads(tmp_path):
    picture = tmp_path / "picture.png"
    picture.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(32))
    with pytest.raises(ValueError) as raised:
        kinema.load(picture)
    message = str(raised.value)
    assert message.startswith(f"{picture}: error: not a motion file Kinema reads")
    assert "BVH (.bvh), glTF (.glb, .gltf), FBX (.fbx)" in message
    assert not isinstance(raised.value, kinema.ParseError)


def test_a_bvh_that_does_not_parse_still_says_where(tmp_path):
    broken = tmp_path / "broken.bvh"
    broken.write_bytes(b"HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n")
    with pytest.raises(kinema.ParseError) as raised:
        kinema.load(broken)
    assert raised.value.line >= 4, "the place the header breaks off"
    np.testing.assert_equal(raised.value.path, str(broken))
