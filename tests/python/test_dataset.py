"""crowdik.dataset (python/crowdik/dataset.py) on a LocalCluster of 2 worker processes: the same
bytes as one process, a worker killed by its pid mid-run losing and duplicating nothing, a run
again writing nothing new, a refused shard recorded with its sentence, the command line."""

import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import crowdik
import crowdik.dataset as dataset

distributed = pytest.importorskip("distributed")

SCENES = os.path.join(os.environ.get("CROWDIK_SOURCE_DIR",
                                     os.path.join(os.path.dirname(__file__), "..", "..")), "scenes")

# 8 shards: the tall test character walking (the built-in walk, its own clip) on a slope and on
# the PNG hills, two crowd seeds each.
SPEC = {
    "scene": {"character": {"gltf": "characters/tall.gltf"}, "terrain": {"type": "plane"},
              "crowd": {"count": 12}, "frames": 40},
    "motions": [None, {"clip": "walk"}],
    "terrains": [{"type": "slope", "angle": 8},
                 {"type": "png", "file": "hills.png", "origin": [0, 0, -8], "cell": 0.1,
                  "height": 3}],
    "seeds": [1, 2],
}


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=40)
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


@pytest.fixture(scope="module")
def one_process(tmp_path_factory):
    """The spec run in this process, no Dask: the bytes every other run must write."""
    out = tmp_path_factory.mktemp("one_process")
    manifest = dataset.generate(SPEC, None, str(out), SCENES, progress=None)
    return out, manifest


def shard_files(out):
    folder = out / "shards"
    return {name: (folder / name).read_bytes() for name in sorted(os.listdir(folder))}


def test_one_process_writes_every_shard(one_process):
    out, manifest = one_process
    assert [s["id"] for s in manifest["shards"]] == [f"shard_{i:05d}" for i in range(8)]
    assert all(s["status"] == "written" for s in manifest["shards"])
    assert list(shard_files(out)) == [f"shard_{i:05d}.npz" for i in range(8)]
    with np.load(out / "shards" / "shard_00005.npz", allow_pickle=False) as npz:
        joints = crowdik.load_character(os.path.join(SCENES, "characters", "tall.gltf")).rig.joint_count
        assert npz["poses"].shape == (40, 12, joints, 7) and npz["poses"].dtype == np.float32
        assert npz["statuses"].dtype == crowdik.HumanoidStatus
        assert npz["chain_statuses"].dtype == crowdik.ChainStatus
        assert str(npz["crowdik_version"]) == crowdik.__version__ and int(npz["seed"]) == 2
        scene = json.loads(bytes(npz["scene_json"]))
        assert scene["motion"] == {"clip": "walk"} and scene["terrain"]["type"] == "slope"
    assert json.loads((out / "manifest.json").read_text()) == manifest


def test_two_workers_write_the_same_bytes(client, one_process, tmp_path):
    reference, expected = one_process
    manifest = dataset.generate(SPEC, client, str(tmp_path), SCENES, progress=None)
    assert manifest == expected
    assert shard_files(tmp_path) == shard_files(reference)
    assert (tmp_path / "manifest.json").read_bytes() == (reference / "manifest.json").read_bytes()


def test_a_worker_killed_mid_run_loses_and_duplicates_nothing(client, one_process, tmp_path):
    reference, _ = one_process
    spec = dict(SPEC, seeds=[1, 2, 3, 4])  # 16 shards: the first 8 are the reference's
    pids = client.run(os.getpid)
    victim = sorted(pids.values())[0]
    killed = {}

    def kill_after_the_first_shard():
        folder = tmp_path / "shards"
        while not (folder.exists() and any(n.endswith(".npz") for n in os.listdir(folder))):
            time.sleep(0.005)
        killed["written"] = sum(n.endswith(".npz") for n in os.listdir(folder))
        os.kill(victim, signal.SIGKILL)

    killer = threading.Thread(target=kill_after_the_first_shard)
    killer.start()
    manifest = dataset.generate(spec, client, str(tmp_path), SCENES, progress=None)
    killer.join()
    assert killed["written"] < 16  # killed before the run was over
    ids = [s["id"] for s in manifest["shards"]]
    assert ids == sorted(set(ids)) and len(ids) == 16
    assert all(s["status"] == "written" for s in manifest["shards"])
    files = shard_files(tmp_path)
    assert list(files) == [f"shard_{i:05d}.npz" for i in range(16)]  # no part file left
    mine = {n: b for n, b in files.items() if int(n[6:11]) in (0, 1, 4, 5, 8, 9, 12, 13)}
    # The spec's seeds axis is last: shards 4k and 4k+1 have seeds 1 and 2, as the reference's
    # 2k and 2k+1.
    theirs = shard_files(reference)
    for k in range(4):
        assert mine[f"shard_{4 * k:05d}.npz"] == theirs[f"shard_{2 * k:05d}.npz"]
        assert mine[f"shard_{4 * k + 1:05d}.npz"] == theirs[f"shard_{2 * k + 1:05d}.npz"]


def test_a_run_again_writes_nothing_new(client, one_process, tmp_path):
    reference, expected = one_process
    out = tmp_path / "resumed"
    dataset.generate(SPEC, None, str(out), SCENES, progress=None)
    os.remove(out / "shards" / "shard_00006.npz")
    (out / "shards" / "shard_00006.npz.part").write_bytes(b"cut short by a killed run")
    before = {n: os.stat(out / "shards" / n).st_mtime_ns for n in os.listdir(out / "shards")}
    lines = []

    class Lines:
        def write(self, text):
            lines.append(text)

        def flush(self):
            pass

    manifest = dataset.generate(SPEC, client, str(out), SCENES, progress=Lines())
    after = {n: os.stat(out / "shards" / n).st_mtime_ns for n in os.listdir(out / "shards")}
    assert manifest == expected and shard_files(out) == shard_files(reference)
    changed = {n for n in after if before.get(n) != after[n]}
    assert changed == {"shard_00006.npz"}  # only the one missing; the part file gone
    assert "8/8 shards (0 failed)" in "".join(lines) and "ETA" in "".join(lines)
    dataset.generate(SPEC, client, str(out), SCENES, progress=None)
    assert {n: os.stat(out / "shards" / n).st_mtime_ns for n in os.listdir(out / "shards")} == after


def test_a_refused_shard_is_recorded_and_the_rest_go_on(tmp_path):
    spec = dict(SPEC, motions=[None], seeds=[1],
                terrains=[{"type": "slope"}, {"type": "png", "file": "missing.png"}])
    manifest = dataset.generate(spec, None, str(tmp_path), SCENES, progress=None)
    good, bad = manifest["shards"]
    assert good["status"] == "written" and (tmp_path / good["file"]).exists()
    assert bad["status"] == "failed" and bad["code"] == "io" and "missing.png" in bad["error"]
    assert not (tmp_path / "shards" / "shard_00001.npz").exists()


def test_the_command_line_against_a_scheduler(client, one_process, tmp_path):
    reference, _ = one_process
    spec = dict(SPEC, seeds=[1])
    (tmp_path / "spec.json").write_text(json.dumps(spec))
    shutil.copy(os.path.join(SCENES, "hills.png"), tmp_path)  # a link out of its folder: refused
    shutil.copytree(os.path.join(SCENES, "characters"), tmp_path / "characters")
    done = subprocess.run([sys.executable, "-m", "crowdik.dataset", str(tmp_path / "spec.json"),
                           "--out", str(tmp_path / "out"), "--scheduler", client.scheduler.address],
                          capture_output=True, text=True, check=True)
    assert "4 shards written, 0 failed" in done.stdout
    assert "4/4 shards" in done.stderr and "walker-frames/s" in done.stderr
    files = shard_files(tmp_path / "out")
    assert files["shard_00000.npz"] == shard_files(reference)["shard_00000.npz"]
