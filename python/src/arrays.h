// The module's array rules: numpy arrays of the layout.h records taken as spans of the same
// bytes, each checked (dtype, contiguity, alignment, writability, size) with a sentence naming
// the argument; crowdik::Error raised as the Python exception crowdik.Error.
#pragma once

#include <crowdik/error.h>
#include <crowdik/layout.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace crowdik::python {

namespace py = pybind11;

// Thrown by the bindings; the module's translator raises it as crowdik.Error with the error's
// code and sentence.
struct Failure {
  Error error;
};

// Throws Failure when the call failed.
inline void Check(Error error) {
  if (error) throw Failure{std::move(error)};
}

// Throws Failure of kInvalidInput with this sentence.
[[noreturn]] inline void Refuse(const std::string& sentence) {
  throw Failure{{ErrorCode::kInvalidInput, sentence}};
}

// The record types that have a numpy dtype, by the name crowdik/__init__.py gives them.
template <typename T>
struct RecordName;
#define CROWDIK_RECORD_NAME(type)               \
  template <>                                   \
  struct RecordName<type> {                     \
    static constexpr const char* value = #type; \
  };
CROWDIK_RECORD_NAME(Chain)
CROWDIK_RECORD_NAME(Joint)
CROWDIK_RECORD_NAME(JointLimit)
CROWDIK_RECORD_NAME(JointPose)
CROWDIK_RECORD_NAME(ChainStatus)
CROWDIK_RECORD_NAME(Humanoid)
CROWDIK_RECORD_NAME(HumanoidTarget)
CROWDIK_RECORD_NAME(GroundState)
CROWDIK_RECORD_NAME(HumanoidStatus)
#undef CROWDIK_RECORD_NAME

// The dtypes registered at import (crowdik._crowdik._register_dtypes), by record name. Held for
// the process's life: never released, so that no dtype outlives the interpreter's end.
py::dict& Dtypes();

// T's registered dtype; Failure when the package has not registered it.
template <typename T>
py::dtype RecordDtype() {
  py::dict& dtypes = Dtypes();
  if (!dtypes.contains(RecordName<T>::value))
    Refuse(std::string("the dtype crowdik.") + RecordName<T>::value +
           " is not registered: import crowdik, not crowdik._crowdik");
  return py::reinterpret_borrow<py::dtype>(dtypes[RecordName<T>::value]);
}

// What a numpy array's dtype, flags and shape say, for the sentences.
inline std::string Describe(const py::array& array) {
  std::string shape;
  for (py::ssize_t d = 0; d < array.ndim(); ++d)
    shape += (d ? ", " : "") + std::to_string(array.shape(d));
  if (array.ndim() == 1) shape += ",";
  return "dtype " + py::str(array.dtype()).cast<std::string>() + ", shape (" + shape + ")";
}

inline py::array AsArray(const py::handle& object, const char* argument, const std::string& want) {
  if (!py::isinstance<py::array>(object))
    Refuse(std::string(argument) + ": expected a numpy array of " + want + ", got " +
           py::str(py::type::of(object)).cast<std::string>());
  return py::reinterpret_borrow<py::array>(object);
}

// The array's bytes when C-contiguous and 4-byte aligned (and writable when asked); else
// Failure naming the argument.
inline void CheckLayout(const py::array& array, const char* argument, const std::string& want,
                        bool writable) {
  if (!(array.flags() & py::array::c_style))
    Refuse(std::string(argument) + ": the array of " + want +
           " is not C-contiguous (a slice or a transpose): pass numpy.ascontiguousarray of it");
  if (reinterpret_cast<std::uintptr_t>(array.data()) % 4 != 0)
    Refuse(std::string(argument) + ": the array of " + want + " is not aligned to 4 bytes");
  if (writable && !array.writeable())
    Refuse(std::string(argument) + ": the array of " + want + " is read-only");
}

// The records of a numpy array: its dtype must be T's registered dtype (any shape,
// C-contiguous, 4-byte aligned), writable when `writable`; else Failure naming `argument`.
// The span is the array's own bytes.
template <typename T>
std::span<T> Records(const py::handle& object, const char* argument, bool writable) {
  const std::string want = std::string("crowdik.") + RecordName<T>::value + " records";
  const py::array array = AsArray(object, argument, want);
  if (!array.dtype().is(RecordDtype<T>()) && !array.dtype().equal(RecordDtype<T>()))
    Refuse(std::string(argument) + ": expected " + want + ", got " + Describe(array));
  CheckLayout(array, argument, want, writable);
  T* data = static_cast<T*>(const_cast<void*>(array.data()));
  return {data, static_cast<std::size_t>(array.size())};
}

// `count` quaternions (x, y, z, w) from a C-contiguous float32 array whose last dimension is 4.
inline std::span<const glm::quat> Quats(const py::handle& object, const char* argument) {
  const std::string want = "float32 quaternions (x, y, z, w)";
  const py::array array = AsArray(object, argument, want);
  if (!array.dtype().equal(py::dtype::of<float>()) || array.ndim() < 1 ||
      array.shape(array.ndim() - 1) != 4)
    Refuse(std::string(argument) + ": expected " + want + " in a last dimension of 4, got " +
           Describe(array));
  CheckLayout(array, argument, want, false);
  return {static_cast<const glm::quat*>(array.data()), static_cast<std::size_t>(array.size() / 4)};
}

// A new C-contiguous array of T's records of this shape, zero-filled.
template <typename T>
py::array NewRecords(const std::vector<py::ssize_t>& shape) {
  py::array array(RecordDtype<T>(), shape);
  std::memset(array.mutable_data(), 0, static_cast<std::size_t>(array.nbytes()));
  return array;
}

// `object` when it is not None (checked as writable Records of exactly the shape's count), else
// a new array of this shape.
template <typename T>
py::array OutputOrNew(const py::object& object, const char* argument,
                      const std::vector<py::ssize_t>& shape) {
  if (object.is_none()) return NewRecords<T>(shape);
  const std::span<T> records = Records<T>(object, argument, true);
  std::size_t count = 1;
  for (py::ssize_t d : shape) count *= static_cast<std::size_t>(d);
  if (records.size() != count)
    Refuse(std::string(argument) + ": expected " + std::to_string(count) + " records, got " +
           std::to_string(records.size()));
  return py::reinterpret_borrow<py::array>(object);
}

}  // namespace crowdik::python
