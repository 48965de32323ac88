// crowdik.cpu: the CPU reference solvers on numpy arrays, the GIL released while they solve.
#include "objects.h"

#include <crowdik/chain_solver.h>
#include <crowdik/humanoid_solver.h>

#include <atomic>
#include <chrono>

namespace crowdik::python {

namespace {

// Milliseconds the last solve of crowdik.cpu spent in the C++ solver (the checks of the arrays
// and their allocation aside): what Python's call costs beyond it is the rest.
std::atomic<double> last_solve_ms = 0.0;  // solves of other threads may end at once

template <typename F>
Error Timed(F&& solve) {
  Error error;
  {
    py::gil_scoped_release release;
    const auto start = std::chrono::steady_clock::now();
    error = solve();
    last_solve_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  return error;
}

py::tuple SolveChains(const py::object& chains, const py::object& joints, const py::object& limits,
                      const py::object& poses, const py::object& statuses, unsigned threads) {
  const ChainBatch batch{Records<Chain>(chains, "chains", false),
                         Records<Joint>(joints, "joints", false),
                         limits.is_none() ? std::span<const JointLimit>()
                                          : Records<JointLimit>(limits, "limits", false)};
  py::array out_poses =
      OutputOrNew<JointPose>(poses, "poses", {static_cast<py::ssize_t>(batch.joints.size())});
  py::array out_statuses = OutputOrNew<ChainStatus>(
      statuses, "statuses", {static_cast<py::ssize_t>(batch.chains.size())});
  const ChainOutput output{Records<JointPose>(out_poses, "poses", true),
                           Records<ChainStatus>(out_statuses, "statuses", true)};
  Check(Timed([&] { return cpu::Solve(batch, output, threads); }));
  return py::make_tuple(out_poses, out_statuses);
}

py::tuple SolveHumanoids(Session& s, const py::object& humanoids, const py::object& locals,
                         const py::object& targets, const py::object& poses,
                         const py::object& chain_statuses, const py::object& statuses,
                         unsigned threads) {
  const FrameArrays frame = CheckFrame(*s.rig, humanoids, locals, targets);
  HumanoidArrays out =
      HumanoidOutputsOrNew(*s.rig, frame.humanoids.size(), poses, chain_statuses, statuses);
  const HumanoidOutput output = out.Output();
  Check(Timed([&] {
    return cpu::SolveHumanoids(s.session, {frame.humanoids, frame.locals, frame.targets}, output,
                               threads);
  }));
  return py::make_tuple(out.poses, out.chain_statuses, out.statuses);
}

}  // namespace

void BindCpu(py::module_& cpu) {
  cpu.doc() =
      "The CPU reference solvers (crowdik::cpu): the same bits as the Vulkan kernels on lavapipe.";
  cpu.def("solve", &SolveChains, py::arg("chains"), py::arg("joints"),
          py::arg("limits") = py::none(), py::arg("poses") = py::none(),
          py::arg("statuses") = py::none(), py::arg("threads") = 1,
          R"(Solves a batch of chains (crowdik::cpu::Solve).

chains: crowdik.Chain records; joints: crowdik.Joint records (each chain's run from its
joint_offset); limits: crowdik.JointLimit records or None. poses (crowdik.JointPose, one per
joint) and statuses (crowdik.ChainStatus, one per chain): arrays to write into, in place, or
None for new ones. threads: 0 for all cores. Returns (poses, statuses). A malformed batch raises
crowdik.Error (nothing solved); a bad chain is flagged INVALID, the rest solved.)");
  cpu.def("solve_humanoids", &SolveHumanoids, py::arg("session"), py::arg("humanoids"),
          py::arg("locals"), py::arg("targets"), py::arg("poses") = py::none(),
          py::arg("chain_statuses") = py::none(), py::arg("statuses") = py::none(),
          py::arg("threads") = 1,
          R"(Solves the session's next frame (crowdik::cpu::SolveHumanoids) and keeps its ground
states for the frame after.

humanoids: crowdik.Humanoid records, one per walker; locals: float32 quaternions (x, y, z, w),
walkers x joints of them (shape (..., 4)); targets: crowdik.HumanoidTarget records, walkers x
chains. poses (walkers, joints), chain_statuses (walkers, chains), statuses (walkers,): arrays
to write into, in place, or None. Returns (poses, chain_statuses, statuses).)");
  cpu.def(
      "last_solve_ms", [] { return last_solve_ms.load(); },
      "Milliseconds the last solve of crowdik.cpu spent in the C++ solver itself.");
}

}  // namespace crowdik::python
