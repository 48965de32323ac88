"""Motion data in bulk: a spec's scenes solved as independent shards on Dask, each written as
numpy arrays (.npz), then a manifest.

    python3 -m crowdik.dataset spec.json --out DIR                    # a LocalCluster here
    python3 -m crowdik.dataset spec.json --out DIR --scheduler tcp://HOST:8786

A spec (JSON; files relative to its folder) names a base scene and the axes to vary:

    {"scene": "scene.json",                      a scene file, or a scene object
     "characters": [{"gltf": "tall.gltf"}, ...], the scene's "character" objects (default: its own)
     "motions": [null, {"clip": "walk"}],        "motion" objects, null for the built-in walk
     "terrains": [{"type": "slope"}, ...],       "terrain" objects (default: the scene's)
     "seeds": [1, 2, 3],                         crowd seeds (default: the scene's)
     "count": 16, "frames": 60,                  walkers and frames of every shard
     "backend": "cpu"}                           or "vulkan": tasks that need the resource
                                                 "vulkan" (dask worker --resources vulkan=1)

Every combination (characters x motions x terrains x seeds) is a shard, numbered in that order:
DIR/shards/shard_NNNNN.npz holds poses (frames, walkers, joints, 7) float32, chain_statuses and
statuses (crowdik.ChainStatus, crowdik.HumanoidStatus records), the shard's scene (scene_json),
its seed and the crowdik version. A shard's bytes depend only on its entry of the spec: never
on the worker, the order or the number of workers. Each is written whole or not at all (a part
file renamed, docs/SECURITY.md), so a task that Dask runs again after a worker died writes the
same bytes under the same name. A shard whose input is refused is recorded in the manifest with
the sentence, and the others go on; a run again into the same DIR skips the shards already
there. DIR/manifest.json lists every shard once, written last.
"""

import argparse
import hashlib
import importlib.util
import io
import itertools
import json
import os
import sys
import time
import uuid
import zipfile

import numpy as np

import crowdik

_ZIP_TIME = (1980, 1, 1, 0, 0, 0)  # every member's date: the bytes must not depend on the clock


def expand(spec, base_dir="."):
    """The spec's shards, in order: a list of dicts {"index", "id", "seed", "scene"}, each
    "scene" the whole scene document that shard solves (its files relative to base_dir)."""
    scene = spec.get("scene")
    if isinstance(scene, str):
        with open(os.path.join(base_dir, scene), encoding="utf-8") as f:
            scene = json.load(f)
    if not isinstance(scene, dict):
        raise ValueError('spec: "scene" must be a scene file or a scene object')
    base = {k: v for k, v in scene.items() if k not in ("outputs", "comment")}
    characters = spec.get("characters", [base.get("character")])
    motions = spec.get("motions", [base.get("motion")])
    terrains = spec.get("terrains", [base.get("terrain")])
    seeds = spec.get("seeds", [base.get("crowd", {}).get("seed", 1)])
    shards = []
    for index, (character, motion, terrain, seed) in enumerate(
            itertools.product(characters, motions, terrains, seeds)):
        document = dict(base)
        for key, value in (("character", character), ("motion", motion), ("terrain", terrain)):
            if value is None:
                document.pop(key, None)
            else:
                document[key] = value
        crowd = dict(document.get("crowd", {}))
        crowd["seed"] = seed
        if "count" in spec:
            crowd["count"] = spec["count"]
        document["crowd"] = crowd
        if "frames" in spec:
            document["frames"] = spec["frames"]
        document["backend"] = spec.get("backend", "cpu")
        shards.append({"index": index, "id": f"shard_{index:05d}", "seed": seed,
                       "scene": document})
    return shards


def _canonical(document):
    return json.dumps(document, sort_keys=True, separators=(",", ":"))


def shard_bytes(shard, base_dir="."):
    """Solves one shard in this process: the .npz file's bytes (deterministic: members in a
    fixed order, uncompressed, dated 1980-01-01). Raises crowdik.Error for a refused input."""
    scene = crowdik.load_scene(shard["scene"], base_dir)
    # One thread: the parallelism is Dask's, a shard per worker thread.
    run = crowdik.run_scene(scene, threads=1)
    members = [
        ("poses", run["poses"]),
        ("chain_statuses", run["chain_statuses"]),
        ("statuses", run["statuses"]),
        ("scene_json", np.frombuffer(_canonical(shard["scene"]).encode(), np.uint8)),
        ("seed", np.array(shard["seed"], np.uint64)),
        ("crowdik_version", np.array(crowdik.__version__)),
    ]
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_STORED) as archive:
        for name, array in members:
            member = io.BytesIO()
            np.lib.format.write_array(member, array, allow_pickle=False)
            info = zipfile.ZipInfo(name + ".npy", date_time=_ZIP_TIME)
            info.external_attr = 0o644 << 16
            archive.writestr(info, member.getvalue())
    return buffer.getvalue(), run["poses"].shape


def run_shard(shard, base_dir, path):
    """A shard's task: solves it and writes its file whole at `path`. Returns its manifest
    entry; a refused input is the entry's "error" (its sentence), not an exception."""
    start = time.monotonic()
    entry = {"id": shard["id"], "index": shard["index"], "seed": shard["seed"]}
    try:
        data, shape = shard_bytes(shard, base_dir)
        crowdik._crowdik._write_bytes(path, data)
    except crowdik.Error as error:
        entry.update(status="failed", code=error.code, error=error.sentence)
        return entry
    entry.update(status="written", file=os.path.join("shards", os.path.basename(path)),
                 frames=shape[0], walkers=shape[1], bytes=len(data),
                 sha256=hashlib.sha256(data).hexdigest(), seconds=time.monotonic() - start)
    return entry


def _written_whole(shard, path):
    """The manifest entry of a shard already at `path` (a file under its final name is whole:
    only a finished part is renamed there), or None when it is missing or holds another scene."""
    try:
        with open(path, "rb") as f:
            data = f.read()
        with np.load(io.BytesIO(data), allow_pickle=False) as npz:
            if bytes(npz["scene_json"]) != _canonical(shard["scene"]).encode():
                return None
            frames, walkers = npz["poses"].shape[:2]
    except (OSError, ValueError, KeyError, zipfile.BadZipFile):
        return None
    return {"id": shard["id"], "index": shard["index"], "seed": shard["seed"], "status": "written",
            "file": os.path.join("shards", os.path.basename(path)), "frames": int(frames),
            "walkers": int(walkers), "bytes": len(data), "sha256": hashlib.sha256(data).hexdigest(),
            "resumed": True}


class _Progress:
    """The client's progress line on stderr: shards done, walker-frames per second, ETA."""

    def __init__(self, total, stream):
        self.total, self.stream, self.start = total, stream, time.monotonic()
        self.done = self.failed = self.walker_frames = 0

    def add(self, entry):
        self.done += 1
        self.failed += entry["status"] == "failed"
        if not entry.get("resumed"):
            self.walker_frames += entry.get("walkers", 0) * entry.get("frames", 0)
        elapsed = max(time.monotonic() - self.start, 1e-9)
        eta = elapsed / self.done * (self.total - self.done)
        print(f"\rcrowdik.dataset: {self.done}/{self.total} shards ({self.failed} failed), "
              f"{self.walker_frames / elapsed:.3g} walker-frames/s, ETA {eta:.0f} s",
              end="" if self.done < self.total else "\n", file=self.stream, flush=True)


def generate(spec, client, out_dir, base_dir=".", progress=sys.stderr):
    """Solves the spec's shards (see the module's help) into out_dir: on the Dask cluster of
    `client` (a distributed.Client), or in this process when client is None. Shards already
    written whole in out_dir are skipped. Writes out_dir/manifest.json last and returns it as a
    dict: {"crowdik_version", "spec", "shards": one entry per shard, in order}."""
    shards = expand(spec, base_dir)
    os.makedirs(os.path.join(out_dir, "shards"), exist_ok=True)
    base_dir = os.path.abspath(base_dir)
    paths = {s["id"]: os.path.abspath(os.path.join(out_dir, "shards", s["id"] + ".npz"))
             for s in shards}
    line = _Progress(len(shards), progress) if progress else None
    entries, pending = {}, []
    for shard in shards:
        entry = _written_whole(shard, paths[shard["id"]])
        if entry:
            entries[shard["id"]] = entry
            if line:
                line.add(entry)
        else:
            pending.append(shard)
    if client is None:
        for shard in pending:
            entries[shard["id"]] = run_shard(shard, base_dir, paths[shard["id"]])
            if line:
                line.add(entries[shard["id"]])
    elif pending:
        from distributed import as_completed
        resources = {"vulkan": 1} if spec.get("backend") == "vulkan" else None
        # Keys of this run's own: a key still held from an earlier run would give its result
        # back without running the task again.
        run = uuid.uuid4().hex[:8]
        futures = [client.submit(run_shard, s, base_dir, paths[s["id"]], pure=False,
                                 key=f"crowdik-{s['id']}-{run}", resources=resources)
                   for s in pending]
        for future in as_completed(futures):
            entry = future.result()
            entries[entry["id"]] = entry
            if line:
                line.add(entry)
    manifest = {"crowdik_version": crowdik.__version__, "spec": spec,
                "shards": [entries[s["id"]] for s in shards]}
    for entry in manifest["shards"]:
        entry.pop("seconds", None)
        entry.pop("resumed", None)
    crowdik._crowdik._write_bytes(os.path.join(out_dir, "manifest.json"),
                                  (json.dumps(manifest, indent=2, sort_keys=True) + "\n").encode())
    return manifest


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python3 -m crowdik.dataset",
        description="Solve a spec's scenes as shards on Dask (help(crowdik.dataset)).")
    parser.add_argument("spec", help="the spec, JSON (its files relative to its folder)")
    parser.add_argument("--out", default="crowdik_dataset", help="the output folder")
    parser.add_argument("--scheduler", help="a Dask scheduler's address (default: a LocalCluster)")
    parser.add_argument("--workers", type=int, default=os.cpu_count(),
                        help="the LocalCluster's worker processes (default: one per core)")
    args = parser.parse_args(argv)
    with open(args.spec, encoding="utf-8") as f:
        spec = json.load(f)
    from distributed import Client, LocalCluster
    if args.scheduler:
        client, cluster = Client(args.scheduler), None
    else:
        resources = {"vulkan": 1} if spec.get("backend") == "vulkan" else None
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, resources=resources)
        client = Client(cluster)
    try:
        # The dashboard's pages need Bokeh (not among python3-distributed's dependencies).
        if importlib.util.find_spec("bokeh") and client.dashboard_link:
            print(f"crowdik.dataset: Dask's dashboard at {client.dashboard_link}", file=sys.stderr)
        manifest = generate(spec, client, args.out, os.path.dirname(os.path.abspath(args.spec)))
    finally:
        client.close()
        if cluster:
            cluster.close()
    failed = [s for s in manifest["shards"] if s["status"] == "failed"]
    for s in failed:
        print(f"crowdik.dataset: {s['id']} failed: {s['error']}", file=sys.stderr)
    print(f"{len(manifest['shards']) - len(failed)} shards written, {len(failed)} failed: "
          f"{os.path.join(args.out, 'manifest.json')}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
