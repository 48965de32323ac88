"""The readers and the scene runner from Python (python/src/model.cpp, scene.cpp): rigs,
characters, terrains and scenes read with the C++ readers' sentences; a scene's run gives
`crowdik run`'s poses (its pose hash) and writes its .glb and BVH byte for byte."""

import json
import os
import shutil
import subprocess

import numpy as np
import pytest

import crowdik

SOURCE = os.environ.get("CROWDIK_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.environ.get("CROWDIK_TOOL", "crowdik")
# The tool has its own sanitizer runtime, if any: not the one preloaded for this interpreter.
TOOL_ENV = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}


@pytest.fixture
def scratch(tmp_path):
    return tmp_path


def test_load_rig_reads_the_shipped_rig_and_names_a_bad_key(scratch):
    rig = crowdik.load_rig(os.path.join(SOURCE, "rigs", "humanoid.json"))
    assert rig.joint_names == crowdik.default_rig().joint_names
    assert rig.joint_count == 22 and rig.chain_index("spine") >= 0
    with open(os.path.join(SOURCE, "rigs", "humanoid.json"), encoding="utf-8") as f:
        document = json.load(f)
    document["max_stepp"] = 0.3
    bad = scratch / "bad.json"
    bad.write_text(json.dumps(document))
    with pytest.raises(crowdik.Error) as refused:
        crowdik.load_rig(str(bad))
    assert refused.value.code == "invalid_input" and "max_stepp" in refused.value.sentence
    with pytest.raises(crowdik.Error) as missing:
        crowdik.load_rig(str(scratch / "none.json"))
    assert missing.value.code == "io" and "none.json" in missing.value.sentence


def test_load_character_with_its_role_map_and_inferred():
    folder = os.path.join(SOURCE, "scenes", "characters")
    given = crowdik.load_character(os.path.join(folder, "tall.gltf"),
                                   os.path.join(folder, "tall.roles.json"))
    inferred = crowdik.load_character(os.path.join(folder, "tall.gltf"))
    assert given.rig.chain_count == inferred.rig.chain_count >= 3
    assert given.rig.joint_names == inferred.rig.joint_names
    assert inferred.inferred and 1.0 < inferred.height < 2.5
    assert any("m" in line for line in inferred.report)


def test_load_terrain_of_each_kind():
    png = crowdik.load_terrain({"type": "png", "file": "hills.png", "cell": 0.1, "height": 3},
                               os.path.join(SOURCE, "scenes"))
    assert png.heights.shape[1] == 401 and 0 <= png.heights.min() <= png.heights.max() <= 3
    stairs = crowdik.load_terrain({"type": "stairs", "steps": 3, "rise": 0.2})
    assert np.isclose(stairs.heights.max(), 0.6)
    own = crowdik.Terrain(np.zeros((3, 4), np.float32), 0.5, (1, 2, 3))
    assert own.origin_ws == (1, 2, 3) and own.heights.shape == (3, 4)
    with pytest.raises(crowdik.Error, match="stair"):
        crowdik.load_terrain({"type": "stair"})
    with pytest.raises(crowdik.Error, match="outside|absolute"):
        crowdik.load_terrain({"type": "png", "file": "../README.md"}, os.path.join(SOURCE, "scenes"))
    with pytest.raises(crowdik.Error, match="^heights:"):
        crowdik.Terrain(np.zeros((3, 4)), 0.5)


def test_scene_sizes_and_backend():
    scene = crowdik.load_scene(os.path.join(SOURCE, "scenes", "hills.json"))
    assert (scene.count, scene.frames, scene.backend, scene.motion) == (1000, 240, "vulkan", "walk")
    scene.count, scene.frames, scene.seed = 4, 3, 9
    run = crowdik.run_scene(scene, backend="cpu")
    assert run["poses"].shape == (3, 4, scene.rig.joint_count, 7)
    assert run["chain_statuses"].shape == (3, 4, scene.rig.chain_count)
    assert scene.backend == "vulkan"  # the run's backend, not the scene's
    with pytest.raises(crowdik.Error, match="backend"):
        crowdik.run_scene(scene, backend="gpu")
    with pytest.raises(crowdik.Error, match="frames"):
        scene.frames = 0


def run_both(scratch, name, document):
    """The scene run by `crowdik run` and by crowdik.run_scene, each into a folder of its own."""
    folder = scratch / name
    folder.mkdir()
    (folder / "scene.json").write_text(json.dumps(document))
    subprocess.run([TOOL, "run", str(folder / "scene.json"), "--out-dir", str(folder / "cli")],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=TOOL_ENV)
    scene = crowdik.load_scene(str(folder / "scene.json"))
    run = crowdik.run_scene(scene, out_dir=str(folder / "py"))
    return folder, run


def test_run_scene_gives_crowdik_runs_poses_and_files(scratch):
    document = {"terrain": {"type": "stairs"}, "crowd": {"count": 6, "seed": 3}, "frames": 12,
                "backend": "cpu",
                "outputs": {"glb": "crowd.glb", "glb_count": 4, "glb_per_file": 3,
                            "bvh": "walker.bvh", "stats": "stats.json"}}
    folder, run = run_both(scratch, "walk", document)
    stats = json.loads((folder / "cli" / "stats.json").read_text())
    assert run["pose_fnv1a"] == stats["pose_fnv1a"]
    mine = json.loads((folder / "py" / "stats.json").read_text())
    assert mine["pose_fnv1a"] == stats["pose_fnv1a"] and mine["humanoids"] == 6
    for name in ("walker.bvh", "crowd/crowd_0000.glb", "crowd/crowd_0003.glb"):
        assert (folder / "py" / name).read_bytes() == (folder / "cli" / name).read_bytes(), name


def test_run_scene_of_a_clip_on_hills(scratch):
    """The shipped scene's character and clip, a few walkers: crowdik run's poses and .glb."""
    shutil.copytree(os.path.join(SOURCE, "scenes"), scratch / "scenes")
    with open(os.path.join(SOURCE, "scenes", "hills.json"), encoding="utf-8") as f:
        document = json.load(f)
    document.update(frames=8, backend="cpu", outputs={"glb": "crowd.glb", "glb_count": 2})
    document["crowd"]["count"] = 5
    (scratch / "scenes" / "few.json").write_text(json.dumps(document))
    subprocess.run([TOOL, "run", str(scratch / "scenes" / "few.json"), "--out-dir",
                    str(scratch / "cli")], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL, env=TOOL_ENV)
    scene = crowdik.load_scene(str(scratch / "scenes" / "few.json"))
    assert scene.motion == "walk" and scene.count == 5
    crowdik.run_scene(scene, out_dir=str(scratch / "py"))
    assert (scratch / "py" / "crowd.glb").read_bytes() == (scratch / "cli" / "crowd.glb").read_bytes()


def test_write_bytes_is_whole_and_refuses_a_bad_folder(scratch):
    path = scratch / "out.bin"
    (scratch / "out.bin.part").write_bytes(b"left by a killed run")
    crowdik._crowdik._write_bytes(str(path), b"whole")
    assert path.read_bytes() == b"whole" and not (scratch / "out.bin.part").exists()
    with pytest.raises(crowdik.Error) as refused:
        crowdik._crowdik._write_bytes(str(scratch / "missing" / "out.bin"), b"x")
    assert refused.value.code == "io" and "missing" in refused.value.sentence
