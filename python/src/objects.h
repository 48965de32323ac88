// The C++ objects the module's Python classes hold, and the functions that bind each part.
#pragma once

#include "arrays.h"

#include <crowdik/humanoid.h>

#include <memory>
#include <utility>

namespace crowdik::python {

// A crowd's session: the rig and terrain it reads kept alive with it.
struct Session {
  std::shared_ptr<const Rig> rig;
  std::shared_ptr<const Terrain> terrain;
  HumanoidSession session;

  Session(std::shared_ptr<const Rig> r, std::shared_ptr<const Terrain> t, std::size_t count)
      : rig(std::move(r)), terrain(std::move(t)), session(*rig, *terrain, count) {}
};

// One frame's animated input of `count` humanoids on a rig, as the solvers take it.
struct FrameArrays {
  std::span<const Humanoid> humanoids;
  std::span<const glm::quat> locals;
  std::span<const HumanoidTarget> targets;
};

// The arrays of a humanoid frame, checked against the rig: humanoids any shape, locals
// humanoids x joints quaternions, targets humanoids x chains; else Failure naming the argument.
FrameArrays CheckFrame(const Rig& rig, const py::handle& humanoids, const py::handle& locals,
                       const py::handle& targets);

// The outputs of a humanoid solve: poses (humanoids, joints), chain statuses (humanoids,
// chains), statuses (humanoids,), the caller's arrays where given (checked), else new ones.
struct HumanoidArrays {
  py::array poses, chain_statuses, statuses;
  HumanoidOutput Output();
};
HumanoidArrays HumanoidOutputsOrNew(const Rig& rig, std::size_t count, const py::object& poses,
                                    const py::object& chain_statuses, const py::object& statuses);

void BindRecords(py::module_& m);  // records.cpp: layout, dtypes, defaults, limit builders
void BindModel(py::module_& m);    // model.cpp: rigs, terrains, characters, sessions, readers
void BindCpu(py::module_& cpu);    // cpu.cpp: crowdik.cpu
void BindVk(py::module_& vk);      // vk.cpp: crowdik.vk
void BindScene(py::module_& m);    // scene.cpp: scenes and their run

}  // namespace crowdik::python
