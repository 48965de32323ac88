"""The Vulkan kernels (crowdik::vk): a device context, the chain solver and the humanoid solver.

    context = crowdik.vk.Context()                  # the first GPU, else lavapipe
    solver = crowdik.vk.ChainSolver(context)        # its pipelines built here
    poses, statuses = solver.solve(chains, joints)  # crowdik.cpu.solve's arrays and bits

help(crowdik.vk.HumanoidSolver) shows the in-place path (map_humanoids, solve_mapped). The GIL
is released while a kernel runs; a solver takes one solve at a time.
"""

from ._crowdik.vk import Context, ChainSolver, HumanoidSolver, list_devices

__all__ = ["Context", "ChainSolver", "HumanoidSolver", "list_devices"]
