"""crowdik.cpu and crowdik.vk (python/src/cpu.cpp, vk.cpp): batches from Python solved bit for bit
as the C++ solvers solve them, on both back ends, in place where asked, with the GIL released;
bad arrays refused with a sentence naming the argument."""

import threading

import numpy as np
import pytest

import crowdik


def random_chains(count, seed):
    """Chains of 3 to 8 joints with poles, hinge limits and targets out of reach among them."""
    rng = np.random.default_rng(seed)
    lengths = rng.integers(3, 9, count)
    offsets = np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.uint32)
    joints = crowdik.records(crowdik.Joint, int(lengths.sum()))
    steps = rng.uniform(0.1, 0.5, (joints.size, 3)).astype(np.float32)
    for c in range(count):
        first = offsets[c]
        steps[first] = 0
        joints["position_ws"][first:first + lengths[c]] = np.cumsum(
            steps[first:first + lengths[c]], axis=0)
    limits = crowdik.hinge_limit((0, 0, 1), (1, 0, 0), 0.0, 2.6)
    joints["limit"][offsets + 1] = 0  # the second joint of each chain: a knee
    chains = crowdik.records(crowdik.Chain, count)
    chains["joint_offset"] = offsets
    chains["joint_count"] = lengths
    chains["effector"] = lengths - 1
    chains["target_position_ws"] = rng.uniform(-3, 3, (count, 3))
    chains["pole_direction_ws"] = (0, 0, 1)
    chains["pole_weight"] = rng.uniform(0, 1, count)
    return chains, joints, limits


@pytest.fixture(scope="module")
def context():
    try:
        return crowdik.vk.Context()
    except crowdik.Error as error:
        if error.code == "no_device":
            pytest.skip(error.sentence)
        raise


@pytest.fixture(scope="module")
def scene():
    scene = crowdik.load_scene({"terrain": {"type": "stairs"}, "crowd": {"count": 24, "seed": 5},
                                "frames": 6})
    return scene


def test_cpu_solve_is_the_same_on_any_thread_count_and_in_place():
    chains, joints, limits = random_chains(500, 1)
    poses, statuses = crowdik.cpu.solve(chains, joints, limits)
    assert np.all(statuses["iterations"] <= 16)
    assert np.any(statuses["flags"] & crowdik.STATUS_REACHED)
    assert np.any(statuses["flags"] & crowdik.STATUS_UNREACHABLE)
    out_poses = crowdik.records(crowdik.JointPose, joints.size)
    out_statuses = crowdik.records(crowdik.ChainStatus, chains.size)
    returned = crowdik.cpu.solve(chains, joints, limits, out_poses, out_statuses, threads=2)
    assert returned[0] is out_poses and returned[1] is out_statuses
    assert out_poses.tobytes() == poses.tobytes()
    assert out_statuses.tobytes() == statuses.tobytes()


def test_chain_kernel_equals_cpu_bit_for_bit(context):
    chains, joints, limits = random_chains(2000, 2)
    cpu = crowdik.cpu.solve(chains, joints, limits)
    solver = crowdik.vk.ChainSolver(context, shapes=[(4, 3)])
    kernel = solver.solve(chains, joints, limits)
    if not context.is_lavapipe:
        pytest.skip("bit-identical results are promised on lavapipe only")
    assert kernel[0].tobytes() == cpu[0].tobytes()
    assert kernel[1].tobytes() == cpu[1].tobytes()
    assert solver.last_timings["chunks"] >= 1


def test_humanoids_from_python_equal_the_scene_run(scene, context):
    """Frame after frame through a session, on the CPU and on the kernel, copying and in place:
    the poses of crowdik.run_scene, which test_files compares with `crowdik run`."""
    run = crowdik.run_scene(scene, backend="cpu")
    rig, terrain = scene.rig, scene.terrain
    cpu_session = crowdik.HumanoidSession(rig, terrain, scene.count)
    vk_session = crowdik.HumanoidSession(rig, terrain, scene.count)
    solver = crowdik.vk.HumanoidSolver(context, rig, terrain, idle_arms_pipeline=False)
    states = np.zeros(scene.count, crowdik.GroundState)
    for frame in range(scene.frames):
        humanoids, locals_, targets = scene.animate(frame)
        poses, chain_statuses, statuses = crowdik.cpu.solve_humanoids(
            cpu_session, humanoids, locals_, targets)
        assert poses.view(np.float32).tobytes() == run["poses"][frame].tobytes()
        assert statuses.tobytes() == run["statuses"][frame].tobytes()
        assert chain_statuses.tobytes() == run["chain_statuses"][frame].tobytes()
        assert cpu_session.states.tobytes() == statuses["state"].tobytes()
        if not context.is_lavapipe:
            continue
        kernel = solver.solve(vk_session, humanoids, locals_, targets)
        assert kernel[0].tobytes() == poses.tobytes() and kernel[2].tobytes() == statuses.tobytes()
        mapped = solver.map_humanoids(scene.count)
        mapped[0][:], mapped[1][:], mapped[2][:], mapped[3][:] = humanoids, locals_, targets, states
        in_place = solver.solve_mapped(scene.count)
        assert not in_place[0].flags.writeable  # the kernel's own memory
        assert np.array_equal(in_place[0].view(np.uint8), poses.view(np.uint8))
        assert in_place[1].tobytes() == chain_statuses.tobytes()
        assert in_place[2].tobytes() == statuses.tobytes()
        states = statuses["state"].copy()


def test_the_gil_is_released_while_solving():
    chains, joints, limits = random_chains(40000, 3)
    chains["max_iterations"] = 64
    chains["tolerance"] = 0
    started, counted = threading.Event(), [0]
    def solve():
        started.set()
        crowdik.cpu.solve(chains, joints, limits)
    thread = threading.Thread(target=solve)
    thread.start()
    started.wait()
    while thread.is_alive():
        counted[0] += 1
    thread.join()
    # Held by the solve, the GIL would let this loop run only before it and after it.
    assert crowdik.cpu.last_solve_ms() > 20
    assert counted[0] > 10000


def test_bad_arrays_name_the_argument():
    chains, joints, limits = random_chains(10, 4)
    cases = [
        (lambda: crowdik.cpu.solve(chains.view(np.uint8), joints),
         "chains: expected crowdik.Chain records"),
        (lambda: crowdik.cpu.solve(chains, joints.tolist()), "joints: expected a numpy array"),
        (lambda: crowdik.cpu.solve(chains, joints[::2]), "joints: the array of crowdik.Joint"),
        (lambda: crowdik.cpu.solve(chains, joints, np.zeros(3, np.float32)),
         "limits: expected crowdik.JointLimit"),
        (lambda: crowdik.cpu.solve(chains, joints, limits, crowdik.records(crowdik.JointPose, 3)),
         "poses: expected"),
    ]
    readonly = crowdik.records(crowdik.ChainStatus, chains.size)
    readonly.flags.writeable = False
    cases.append((lambda: crowdik.cpu.solve(chains, joints, limits, None, readonly),
                  "statuses: the array of crowdik.ChainStatus records is read-only"))
    for call, start in cases:
        with pytest.raises(crowdik.Error) as refused:
            call()
        assert refused.value.code == "invalid_input"
        assert refused.value.sentence.startswith(start), refused.value.sentence


def test_nan_flags_only_its_chain():
    chains, joints, limits = random_chains(10, 5)
    clean = crowdik.cpu.solve(chains, joints, limits)
    chains["target_position_ws"][3] = np.nan
    poses, statuses = crowdik.cpu.solve(chains, joints, limits)
    assert statuses["flags"][3] == crowdik.STATUS_INVALID
    others = np.arange(10) != 3
    assert statuses[others].tobytes() == clean[1][others].tobytes()


def test_a_malformed_batch_raises_the_cpp_sentence():
    chains, joints, limits = random_chains(3, 6)
    chains["joint_offset"][2] = 10**6
    with pytest.raises(crowdik.Error) as refused:
        crowdik.cpu.solve(chains, joints, limits)
    assert refused.value.code == "invalid_input" and "chain 2" in refused.value.sentence


def test_humanoid_arrays_are_checked_against_the_rig(scene):
    session = crowdik.HumanoidSession(scene.rig, scene.terrain, scene.count)
    humanoids, locals_, targets = scene.animate(0)
    with pytest.raises(crowdik.Error, match="^locals: expected"):
        crowdik.cpu.solve_humanoids(session, humanoids, np.ascontiguousarray(locals_[:, :-1]), targets)
    with pytest.raises(crowdik.Error, match="^targets: expected"):
        crowdik.cpu.solve_humanoids(session, humanoids, locals_, targets[:-1])
    with pytest.raises(crowdik.Error, match="^locals: expected float32"):
        crowdik.cpu.solve_humanoids(session, humanoids, locals_.astype(np.float64), targets)


def test_help_explains_the_solvers():
    assert "map_humanoids" in crowdik.vk.HumanoidSolver.__doc__
    assert "solve_mapped" in crowdik.vk.HumanoidSolver.solve_mapped.__doc__
    assert "threads" in crowdik.cpu.solve.__doc__
    assert "sentence" in crowdik.Error.__doc__
