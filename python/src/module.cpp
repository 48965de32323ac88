// crowdik._crowdik: the compiled part of the Python package crowdik (python/crowdik), the C++
// API of crowdik on numpy arrays whose bytes are the layout.h records. docs/PYTHON.md.
#include "objects.h"

namespace crowdik::python {

namespace {

const char* CodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kNone:
      return "none";
    case ErrorCode::kInvalidInput:
      return "invalid_input";
    case ErrorCode::kUnsupported:
      return "unsupported";
    case ErrorCode::kNoDevice:
      return "no_device";
    case ErrorCode::kOutOfMemory:
      return "out_of_memory";
    case ErrorCode::kVulkan:
      return "vulkan";
    case ErrorCode::kIo:
      return "io";
  }
  return "unknown";
}

constexpr const char* kErrorDoc = R"(What a crowdik call refused or what failed (crowdik::Error).

code: "invalid_input" (an argument or input breaks the call's contract: fix it), "unsupported",
"no_device", "out_of_memory", "vulkan" or "io" (a file not written or read); sentence: what went
wrong, naming the argument, key or file; vk_result: a failed Vulkan call's VkResult, else 0.)";

}  // namespace

}  // namespace crowdik::python

PYBIND11_MODULE(_crowdik, m) {
  namespace py = pybind11;
  using namespace crowdik::python;
  m.doc() = "The compiled part of crowdik: import crowdik.";
  m.attr("__version__") = CROWDIK_VERSION;
  // Never released: the translator may run until the interpreter's end.
  static py::object* error_type = new py::object(py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc("crowdik.Error", kErrorDoc, PyExc_Exception, nullptr)));
  m.attr("Error") = *error_type;
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const Failure& failure) {
      py::object error = (*error_type)(failure.error.message);
      error.attr("code") = CodeName(failure.error.code);
      error.attr("sentence") = failure.error.message;
      error.attr("vk_result") = failure.error.vk_result;
      PyErr_SetObject(error_type->ptr(), error.ptr());
    }
  });
  BindRecords(m);
  BindModel(m);
  BindScene(m);
  py::module_ cpu = m.def_submodule("cpu");
  BindCpu(cpu);
  py::module_ vk = m.def_submodule("vk");
  BindVk(vk);
}
