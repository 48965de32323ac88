"""The CPU reference solvers (crowdik::cpu): the same bits as the Vulkan kernels on lavapipe.

    poses, statuses = crowdik.cpu.solve(chains, joints, limits=None)
    poses, chain_statuses, statuses = crowdik.cpu.solve_humanoids(session, humanoids, locals,
                                                                  targets)

Both take numpy arrays of crowdik's records as they are (no copy) and release the GIL while
they solve; outputs may be given to be written in place. help(crowdik.cpu.solve) says more.
"""

from ._crowdik.cpu import solve, solve_humanoids, last_solve_ms

__all__ = ["solve", "solve_humanoids", "last_solve_ms"]
