"""Run inside Blender: every bone head of each FBX file at frames given, in world space.

    blender -b --factory-startup --python blender_fbx_heads.py -- OUT.json OFFSETS FILE...

OFFSETS: frames after the scene's first, comma-separated ("0,10,end" takes the last).
Writes {file: {"fps": ..., "frames": {offset: {bone: [x, y, z]}}, "import_seconds": ...}}.
Blender's FBX importer needs numpy older than 1.24 on PYTHONPATH (Debian's is 1.24).
"""

import json
import sys
import time

import bpy

args = sys.argv[sys.argv.index("--") + 1 :]
out, offsets, files = args[0], args[1].split(","), args[2:]
report = {}
for path in files:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    started = time.perf_counter()
    try:
        bpy.ops.import_scene.fbx(filepath=path)
    except Exception as error:  # Blender refuses ASCII FBX and FBX 6.1
        report[path] = {"error": str(error).splitlines()[0]}
        continue
    scene = bpy.context.scene
    scene.frame_set(scene.frame_start)
    seconds = time.perf_counter() - started
    armatures = [o for o in scene.objects if o.type == "ARMATURE"]
    # The take's frames: the first armature's action's (the importer leaves the scene's
    # range as it was).
    actions = [a.animation_data.action for a in armatures if a.animation_data and a.animation_data.action]
    first, last = (int(round(f)) for f in actions[0].frame_range) if actions else (scene.frame_start, scene.frame_end)
    frames = {}
    for offset in offsets:
        frame = last if offset == "end" else min(first + int(offset), last)
        scene.frame_set(frame)
        heads = {}
        for armature in armatures:
            for bone in armature.pose.bones:
                heads[bone.name] = list(armature.matrix_world @ bone.head)
        frames[str(frame - first)] = heads
    report[path] = {
        "fps": scene.render.fps / scene.render.fps_base,
        "frames": frames,
        "import_seconds": seconds,
    }
with open(out, "w") as f:
    json.dump(report, f)
