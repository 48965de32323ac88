// crowdik.vk: the Vulkan context and the two kernels' solvers on numpy arrays, the GIL
// released while they solve; the humanoid solver's mapped buffers as numpy views (in place).
#include "objects.h"

#include <crowdik/vk.h>

#include <pybind11/stl.h>

#include <chrono>
#include <memory>

namespace crowdik::python {

namespace {

struct Context {
  std::unique_ptr<vk::Context> context;
};

struct ChainSolver {
  std::shared_ptr<Context> context;
  std::unique_ptr<vk::ChainSolver> solver;
  double last_solve_ms = 0.0;
};

struct HumanoidSolver {
  std::shared_ptr<Context> context;
  std::shared_ptr<const Rig> rig;
  std::shared_ptr<const Terrain> terrain;
  std::unique_ptr<vk::HumanoidSolver> solver;
  vk::MappedHumanoids mapped;  // the last map_humanoids
  double last_solve_ms = 0.0;
};

template <typename F>
Error Timed(double& ms, F&& solve) {
  Error error;
  py::gil_scoped_release release;
  const auto start = std::chrono::steady_clock::now();
  error = solve();
  ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return error;
}

py::dict Timings(const vk::SolveTimings& t) {
  py::dict d;
  d["upload_ms"] = t.upload_ms;
  d["dispatch_ms"] = t.dispatch_ms;
  d["readback_ms"] = t.readback_ms;
  d["chunks"] = t.chunks;
  d["dispatches"] = t.dispatches;
  return d;
}

// A numpy view of T records at `data`, rows `stride` bytes apart, owned by `owner`.
template <typename T>
py::array View(const py::object& owner, const void* data, std::vector<py::ssize_t> shape,
               std::vector<py::ssize_t> strides) {
  return py::array(RecordDtype<T>(), std::move(shape), std::move(strides), data, owner);
}

// The same, read-only: the kernel's results.
template <typename T>
py::array ReadOnlyView(const py::object& owner, const void* data, std::vector<py::ssize_t> shape,
                       std::vector<py::ssize_t> strides) {
  py::array view = View<T>(owner, data, std::move(shape), std::move(strides));
  view.attr("flags").attr("writeable") = false;
  return view;
}

constexpr const char* kContextDoc = R"(A Vulkan instance and device with one compute queue
(crowdik::vk::Context).

device_index >= 0 picks that device; else the first discrete GPU among the devices whose name
contains device_name, else the first integrated, virtual or CPU device. validation enables the
Khronos validation layer. Raises crowdik.Error (code "no_device" without a loader or device).)";

constexpr const char* kChainSolverDoc = R"(The FABRIK chain kernel (crowdik::vk::ChainSolver).

Its pipelines are built at creation: shapes, a list of (joint_count, effector) pairs, get a
kernel of their own, unrolled, much faster for those chains. solve() takes the arrays of
crowdik.cpu.solve and writes the same bits on lavapipe. Not thread-safe: one solve at a time.)";

constexpr const char* kHumanoidSolverDoc = R"(The humanoid kernel for one rig on a terrain
(crowdik::vk::HumanoidSolver).

Built for the rig at creation (seconds on lavapipe: create solvers at start-up). Two ways to
solve a frame:

  poses, chain_statuses, statuses = solver.solve(session, humanoids, locals, targets)
      the arrays of crowdik.cpu.solve_humanoids, copied in and out; the session's ground states
      go in and the solved frame's are kept for the next.

  humanoids, locals, targets, states = solver.map_humanoids(n)
  ... write the frame into them ...
  poses, chain_statuses, statuses = solver.solve_mapped(n)
      in place: numpy views of the solver's own buffers, nothing copied in or out. The views
      are valid until the next map_humanoids or solve of more humanoids; the caller feeds
      statuses["state"] to the next frame's states. At most max_mapped_humanoids humanoids.

The same bits as the CPU reference on lavapipe. Not thread-safe.)";

}  // namespace

void BindVk(py::module_& vkm) {
  vkm.doc() = "The Vulkan kernels (crowdik::vk): a context, the chain and humanoid solvers.";
  py::class_<Context, std::shared_ptr<Context>>(vkm, "Context", kContextDoc)
      .def(py::init([](int device_index, const std::string& device_name, bool validation) {
             auto c = std::make_shared<Context>();
             Error error;
             {
               py::gil_scoped_release release;
               error = vk::Context::Create({validation, device_index, device_name}, c->context);
             }
             Check(std::move(error));
             return c;
           }),
           py::arg("device_index") = -1, py::arg("device_name") = "", py::arg("validation") = false)
      .def_property_readonly("device_name",
                             [](const Context& c) { return c.context->device().name; })
      .def_property_readonly("device_type",
                             [](const Context& c) { return c.context->device().type; })
      .def_property_readonly("driver", [](const Context& c) { return c.context->driver(); })
      .def_property_readonly("is_lavapipe",
                             [](const Context& c) { return c.context->is_lavapipe(); })
      .def_property_readonly("validation_messages",
                             [](const Context& c) { return c.context->validation_messages(); });
  vkm.def(
      "list_devices",
      [] {
        std::vector<vk::PhysicalDeviceInfo> devices;
        Check(vk::Context::ListDevices(devices));
        py::list out;
        for (const auto& d : devices) out.append(py::make_tuple(d.index, d.name, d.type));
        return out;
      },
      "The physical devices the Vulkan loader sees: (index, name, type) each.");

  py::class_<ChainSolver>(vkm, "ChainSolver", kChainSolverDoc)
      .def(py::init([](std::shared_ptr<Context> context, std::uint32_t local_size,
                       const std::vector<std::pair<std::uint32_t, std::uint32_t>>& shapes) {
             auto s = std::make_unique<ChainSolver>();
             s->context = std::move(context);
             vk::ChainSolverDesc desc;
             desc.local_size = local_size;
             for (const auto& [joints, effector] : shapes)
               desc.shapes.push_back({joints, effector});
             Error error;
             {
               py::gil_scoped_release release;
               error = vk::ChainSolver::Create(*s->context->context, desc, s->solver);
             }
             Check(std::move(error));
             return s;
           }),
           py::arg("context"), py::arg("local_size") = 64,
           py::arg("shapes") = std::vector<std::pair<std::uint32_t, std::uint32_t>>{})
      .def(
          "solve",
          [](ChainSolver& s, const py::object& chains, const py::object& joints,
             const py::object& limits, const py::object& poses, const py::object& statuses) {
            const ChainBatch batch{Records<Chain>(chains, "chains", false),
                                   Records<Joint>(joints, "joints", false),
                                   limits.is_none() ? std::span<const JointLimit>()
                                                    : Records<JointLimit>(limits, "limits", false)};
            py::array p = OutputOrNew<JointPose>(poses, "poses",
                                                 {static_cast<py::ssize_t>(batch.joints.size())});
            py::array st = OutputOrNew<ChainStatus>(
                statuses, "statuses", {static_cast<py::ssize_t>(batch.chains.size())});
            const ChainOutput output{Records<JointPose>(p, "poses", true),
                                     Records<ChainStatus>(st, "statuses", true)};
            Check(Timed(s.last_solve_ms, [&] { return s.solver->Solve(batch, output); }));
            return py::make_tuple(p, st);
          },
          py::arg("chains"), py::arg("joints"), py::arg("limits") = py::none(),
          py::arg("poses") = py::none(), py::arg("statuses") = py::none(),
          "Solves the batch on the device: the arguments and results of crowdik.cpu.solve.")
      .def_property_readonly("last_timings",
                             [](const ChainSolver& s) { return Timings(s.solver->last_timings()); })
      .def_readonly("last_solve_ms", &ChainSolver::last_solve_ms,
                    "Milliseconds the last solve spent in the C++ solver.")
      .def_property_readonly("creation_ms",
                             [](const ChainSolver& s) { return s.solver->creation_ms(); });

  py::class_<HumanoidSolver>(vkm, "HumanoidSolver", kHumanoidSolverDoc)
      .def(py::init([](std::shared_ptr<Context> context, std::shared_ptr<const Rig> rig,
                       std::shared_ptr<const Terrain> terrain, std::uint32_t local_size,
                       bool idle_arms_pipeline) {
             auto s = std::make_unique<HumanoidSolver>();
             s->context = std::move(context);
             s->rig = std::move(rig);
             s->terrain = std::move(terrain);
             vk::HumanoidSolverDesc desc;
             desc.local_size = local_size;
             desc.idle_arms_pipeline = idle_arms_pipeline;
             Error error;
             {
               py::gil_scoped_release release;
               error = vk::HumanoidSolver::Create(*s->context->context, *s->rig, *s->terrain, desc,
                                                  s->solver);
             }
             Check(std::move(error));
             return s;
           }),
           py::arg("context"), py::arg("rig"), py::arg("terrain"), py::arg("local_size") = 8,
           py::arg("idle_arms_pipeline") = true)
      .def(
          "set_terrain",
          [](HumanoidSolver& s, std::shared_ptr<const Terrain> terrain) {
            Check(s.solver->SetTerrain(*terrain));
            s.terrain = std::move(terrain);
          },
          py::arg("terrain"),
          "Moves the solver to another terrain (its heights copied to the device).")
      .def(
          "solve",
          [](HumanoidSolver& s, Session& session, const py::object& humanoids,
             const py::object& locals, const py::object& targets, const py::object& poses,
             const py::object& chain_statuses, const py::object& statuses) {
            if (session.rig.get() != s.rig.get() || session.terrain.get() != s.terrain.get())
              Refuse("session: made for another rig or terrain than the solver's");
            const FrameArrays frame = CheckFrame(*s.rig, humanoids, locals, targets);
            HumanoidArrays out = HumanoidOutputsOrNew(*s.rig, frame.humanoids.size(), poses,
                                                      chain_statuses, statuses);
            const HumanoidOutput output = out.Output();
            Check(Timed(s.last_solve_ms, [&] {
              return s.solver->Solve(session.session,
                                     {frame.humanoids, frame.locals, frame.targets}, output);
            }));
            return py::make_tuple(out.poses, out.chain_statuses, out.statuses);
          },
          py::arg("session"), py::arg("humanoids"), py::arg("locals"), py::arg("targets"),
          py::arg("poses") = py::none(), py::arg("chain_statuses") = py::none(),
          py::arg("statuses") = py::none(),
          "The session's next frame on the device: the arguments and results of\n"
          "crowdik.cpu.solve_humanoids.")
      .def(
          "map_humanoids",
          [](py::object self, std::size_t count) {
            HumanoidSolver& s = self.cast<HumanoidSolver&>();
            Check(s.solver->MapHumanoids(count, s.mapped));
            const auto n = static_cast<py::ssize_t>(count);
            const auto joints = static_cast<py::ssize_t>(s.rig->joints.size());
            const auto chains = static_cast<py::ssize_t>(s.rig->chains.size());
            py::array locals(py::dtype::of<float>(), {n, joints, py::ssize_t{4}},
                             reinterpret_cast<float*>(s.mapped.locals.data()), self);
            return py::make_tuple(
                View<Humanoid>(self, s.mapped.humanoids.data(), {n}, {sizeof(Humanoid)}), locals,
                View<HumanoidTarget>(self, s.mapped.targets.data(), {n, chains},
                                     {chains * py::ssize_t{sizeof(HumanoidTarget)},
                                      py::ssize_t{sizeof(HumanoidTarget)}}),
                View<GroundState>(self, s.mapped.states.data(), {n}, {sizeof(GroundState)}));
          },
          py::arg("count"),
          "The solver's input buffers for `count` humanoids, as writable numpy views:\n"
          "(humanoids, locals (count, joints, 4), targets (count, chains), states).")
      .def(
          "solve_mapped",
          [](py::object self, std::size_t count) {
            HumanoidSolver& s = self.cast<HumanoidSolver&>();
            if (count > s.mapped.humanoids.size())
              Refuse("count: " + std::to_string(count) + " humanoids, but map_humanoids gave " +
                     std::to_string(s.mapped.humanoids.size()));
            const HumanoidBatch batch{s.rig.get(),
                                      s.terrain.get(),
                                      s.mapped.humanoids.first(count),
                                      s.mapped.locals.first(count * s.rig->joints.size()),
                                      s.mapped.targets.first(count * s.rig->chains.size()),
                                      s.mapped.states.first(count)};
            vk::HumanoidRecords records;
            Check(Timed(s.last_solve_ms, [&] { return s.solver->Solve(batch, records); }));
            const auto n = static_cast<py::ssize_t>(count);
            const auto joints = static_cast<py::ssize_t>(s.rig->joints.size());
            const auto chains = static_cast<py::ssize_t>(s.rig->chains.size());
            if (count == 0)
              return py::make_tuple(NewRecords<JointPose>({0, joints}),
                                    NewRecords<ChainStatus>({0, chains}),
                                    NewRecords<HumanoidStatus>({0}));
            // Each humanoid's record is one stride from the last.
            const auto* first = reinterpret_cast<const unsigned char*>(records.poses(0).data());
            const py::ssize_t stride =
                count > 1 ? reinterpret_cast<const unsigned char*>(records.poses(1).data()) - first
                          : 0;
            return py::make_tuple(
                ReadOnlyView<JointPose>(self, records.poses(0).data(), {n, joints},
                                        {stride, py::ssize_t{sizeof(JointPose)}}),
                ReadOnlyView<ChainStatus>(self, records.chain_statuses(0).data(), {n, chains},
                                          {stride, py::ssize_t{sizeof(ChainStatus)}}),
                ReadOnlyView<HumanoidStatus>(self, &records.status(0), {n}, {stride}));
          },
          py::arg("count"),
          "Solves the first `count` humanoids of the mapped buffers, in place: returns read-only\n"
          "views (poses, chain_statuses, statuses) of the solver's memory, valid until its next\n"
          "map_humanoids or solve.")
      .def_property_readonly(
          "max_mapped_humanoids",
          [](const HumanoidSolver& s) { return s.solver->max_mapped_humanoids(); })
      .def_property_readonly(
          "last_timings", [](const HumanoidSolver& s) { return Timings(s.solver->last_timings()); })
      .def_readonly("last_solve_ms", &HumanoidSolver::last_solve_ms,
                    "Milliseconds the last solve spent in the C++ solver.")
      .def_property_readonly("creation_ms",
                             [](const HumanoidSolver& s) { return s.solver->creation_ms(); });
}

}  // namespace crowdik::python
