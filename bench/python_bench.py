"""The Python package's benchmark (docs/PERFORMANCE.md, "From Python"): what a solve called from
Python costs beyond the same C++ solve, and crowdik.dataset's throughput on 1 and 2 worker
processes.

    PYTHONPATH=build/python python3 bench/python_bench.py [--skip-vulkan] [--skip-dataset]

Per batch size: the median over repeats of the Python call's wall time, and of the C++ solve's
own time inside that call (crowdik.cpu.last_solve_ms, a solver's last_solve_ms): the
difference is the Python side (the arrays' checks, new output arrays, the GIL released and
taken back). Prints Markdown rows.
"""

import argparse
import os
import statistics
import tempfile
import time

import numpy as np

import crowdik
import crowdik.dataset


def chains_of_4(count, seed=1):
    """Chains of 4 joints with poles, a hinge each and targets out of reach among them."""
    rng = np.random.default_rng(seed)
    positions = np.cumsum(rng.uniform(0.1, 0.5, (count, 4, 3)), axis=1)
    positions -= positions[:, :1]
    chains, joints = crowdik.chains_from_positions(positions, rng.uniform(-2, 2, (count, 3)),
                                                   pole_direction_ws=(0, 0, 1), pole_weight=0.5)
    joints["limit"][1::4] = 0
    return chains, joints, crowdik.hinge_limit((0, 0, 1), (1, 0, 0), 0.0, 2.6)


def timed(call, cpp_ms, repeats):
    """Medians (wall ms, C++ ms) of `repeats` calls."""
    walls, cpps = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        walls.append((time.perf_counter() - start) * 1e3)
        cpps.append(cpp_ms())
    return statistics.median(walls), statistics.median(cpps)


def row(what, items, wall, cpp):
    print(f"| {what} | {items:,} | {cpp:.4g} | {wall:.4g} | {(wall - cpp) * 1e3:.3g} | "
          f"{wall / cpp:.3g}x |")


def repeats_for(items):
    return 200 if items == 1 else 20 if items <= 1000 else 5


def bench_chains(context):
    for count in (1, 1000, 100000):
        chains, joints, limits = chains_of_4(count)
        wall, cpp = timed(lambda: crowdik.cpu.solve(chains, joints, limits),
                          crowdik.cpu.last_solve_ms, repeats_for(count))
        row("chains of 4, CPU 1 thread, new outputs", count, wall, cpp)
        poses, statuses = crowdik.cpu.solve(chains, joints, limits)
        wall, cpp = timed(lambda: crowdik.cpu.solve(chains, joints, limits, poses, statuses),
                          crowdik.cpu.last_solve_ms, repeats_for(count))
        row("chains of 4, CPU 1 thread, in place", count, wall, cpp)
        if context:
            solver = crowdik.vk.ChainSolver(context, shapes=[(4, 3)])
            solver.solve(chains, joints, limits)  # buffers sized
            wall, cpp = timed(lambda: solver.solve(chains, joints, limits, poses, statuses),
                              lambda: solver.last_solve_ms, repeats_for(count))
            row("chains of 4, kernel, in place", count, wall, cpp)


def bench_humanoids(context):
    # Room for 100,000 walkers in lanes at shoulder width.
    scene = crowdik.load_scene({"terrain": {"type": "plane", "length": 400, "depth": 400,
                                            "cell": 0.5}, "crowd": {"count": 1}, "frames": 2})
    rig, terrain = scene.rig, scene.terrain
    solver = crowdik.vk.HumanoidSolver(context, rig, terrain) if context else None
    for count in (1, 1000, 100000):
        scene.count = count
        humanoids, locals_, targets = scene.animate(1)
        session = crowdik.HumanoidSession(rig, terrain, count)
        out = crowdik.cpu.solve_humanoids(session, humanoids, locals_, targets)
        wall, cpp = timed(lambda: crowdik.cpu.solve_humanoids(session, humanoids, locals_,
                                                              targets, *out),
                          crowdik.cpu.last_solve_ms, repeats_for(count))
        row("humanoids, CPU 1 thread, in place", count, wall, cpp)
        if solver:
            session = crowdik.HumanoidSession(rig, terrain, count)
            solver.solve(session, humanoids, locals_, targets, *out)
            wall, cpp = timed(lambda: solver.solve(session, humanoids, locals_, targets, *out),
                              lambda: solver.last_solve_ms, repeats_for(count))
            row("humanoids, kernel, in place", count, wall, cpp)


def bench_dataset():
    from distributed import Client, LocalCluster
    spec = {"scene": {"terrain": {"type": "course"}, "crowd": {"count": 64}, "frames": 240},
            "seeds": list(range(1, 9)), "backend": "cpu"}
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, dashboard_address=None,
                          silence_logs=40) as cluster, Client(cluster) as client, \
                tempfile.TemporaryDirectory() as out:
            client.submit(crowdik.dataset.expand, spec).result()  # workers up, crowdik imported
            start = time.perf_counter()
            manifest = crowdik.dataset.generate(spec, client, out, progress=None)
            seconds = time.perf_counter() - start
            walker_frames = sum(s["walkers"] * s["frames"] for s in manifest["shards"])
            size = sum(s["bytes"] for s in manifest["shards"])
            print(f"| {workers} worker process{'es' if workers > 1 else ''} | "
                  f"{len(manifest['shards'])} shards of 64 walkers x 240 frames | "
                  f"{walker_frames / seconds:.3g} walker-frames/s | {seconds:.3g} s | "
                  f"{size / seconds / 1e6:.3g} MB/s written |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--skip-vulkan", action="store_true")
    parser.add_argument("--skip-dataset", action="store_true")
    args = parser.parse_args()
    context = None if args.skip_vulkan else crowdik.vk.Context()
    if context:
        print(f"device: {context.device_name} ({context.driver}); {os.cpu_count()} cores")
    print("| solve | items | C++ solve (ms) | from Python (ms) | overhead (us) | ratio |")
    print("|---|---:|---:|---:|---:|---:|")
    bench_chains(context)
    bench_humanoids(context)
    if not args.skip_dataset:
        print("| dataset | shards | throughput | wall | written |")
        print("|---|---|---:|---:|---:|")
        bench_dataset()


if __name__ == "__main__":
    main()
