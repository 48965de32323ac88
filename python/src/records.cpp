// The records' layout for crowdik/__init__.py to check its dtypes against, each record's C++
// default, and the joint limit builders of crowdik/chain.h.
#include "objects.h"

#include <crowdik/chain.h>

#include <cstddef>
#include <string>

namespace crowdik::python {

py::dict& Dtypes() {
  static py::dict* dtypes = new py::dict();  // never released: see arrays.h
  return *dtypes;
}

namespace {

void RegisterDtype(const std::string& name, const py::object& dtype) {
  static const char* const kNames[] = {
      RecordName<Chain>::value,          RecordName<Joint>::value,
      RecordName<JointLimit>::value,     RecordName<JointPose>::value,
      RecordName<ChainStatus>::value,    RecordName<Humanoid>::value,
      RecordName<HumanoidTarget>::value, RecordName<GroundState>::value,
      RecordName<HumanoidStatus>::value};
  for (const char* known : kNames)
    if (name == known) {
      Dtypes()[py::str(name)] = py::dtype::from_args(dtype);
      return;
    }
  Refuse("no record type is named " + name);
}

// (size, {field: offset}) of each record type, from the compiler.
py::dict Layout() {
  py::dict layout;
  auto add = [&](const char* name, std::size_t size, py::dict fields) {
    layout[name] = py::make_tuple(size, fields);
  };
#define CROWDIK_FIELD(type, field) fields[#field] = offsetof(type, field)
  {
    py::dict fields;
    CROWDIK_FIELD(Chain, joint_offset);
    CROWDIK_FIELD(Chain, joint_count);
    CROWDIK_FIELD(Chain, effector);
    CROWDIK_FIELD(Chain, max_iterations);
    CROWDIK_FIELD(Chain, target_position_ws);
    CROWDIK_FIELD(Chain, tolerance);
    CROWDIK_FIELD(Chain, target_rotation_ws);
    CROWDIK_FIELD(Chain, orientation_weight);
    CROWDIK_FIELD(Chain, pole_direction_ws);
    CROWDIK_FIELD(Chain, pole_weight);
    CROWDIK_FIELD(Chain, root_parent_rotation_ws);
    CROWDIK_FIELD(Chain, ik_weight);
    add("Chain", sizeof(Chain), fields);
  }
  {
    py::dict fields;
    CROWDIK_FIELD(Joint, position_ws);
    CROWDIK_FIELD(Joint, rotation_ws);
    CROWDIK_FIELD(Joint, orientation_weight);
    CROWDIK_FIELD(Joint, limit);
    add("Joint", sizeof(Joint), fields);
  }
  {
    py::dict fields;
    CROWDIK_FIELD(JointLimit, type);
    CROWDIK_FIELD(JointLimit, axis_ls);
    CROWDIK_FIELD(JointLimit, reference_ls);
    CROWDIK_FIELD(JointLimit, hinge_min_cos);
    CROWDIK_FIELD(JointLimit, hinge_min_sin);
    CROWDIK_FIELD(JointLimit, hinge_max_cos);
    CROWDIK_FIELD(JointLimit, hinge_max_sin);
    CROWDIK_FIELD(JointLimit, cone_cos);
    CROWDIK_FIELD(JointLimit, cone_sin);
    CROWDIK_FIELD(JointLimit, twist_min_half_cos);
    CROWDIK_FIELD(JointLimit, twist_min_half_sin);
    CROWDIK_FIELD(JointLimit, twist_max_half_cos);
    CROWDIK_FIELD(JointLimit, twist_max_half_sin);
    add("JointLimit", sizeof(JointLimit), fields);
  }
  {
    py::dict fields;
    CROWDIK_FIELD(JointPose, position_ws);
    CROWDIK_FIELD(JointPose, rotation_ws);
    add("JointPose", sizeof(JointPose), fields);
  }
  {
    py::dict fields;
    CROWDIK_FIELD(ChainStatus, iterations);
    CROWDIK_FIELD(ChainStatus, flags);
    CROWDIK_FIELD(ChainStatus, distance);
    add("ChainStatus", sizeof(ChainStatus), fields);
  }
  {
    py::dict fields;
    CROWDIK_FIELD(Humanoid, root_position_ws);
    CROWDIK_FIELD(Humanoid, scale);
    CROWDIK_FIELD(Humanoid, root_rotation_ws);
    CROWDIK_FIELD(Humanoid, floor_y);
    CROWDIK_FIELD(Humanoid, ground_weight);
    CROWDIK_FIELD(Humanoid, dt);
    add("Humanoid", sizeof(Humanoid), fields);
  }
  {
    py::dict fields;
    CROWDIK_FIELD(HumanoidTarget, position_ws);
    CROWDIK_FIELD(HumanoidTarget, weight);
    CROWDIK_FIELD(HumanoidTarget, rotation_ws);
    CROWDIK_FIELD(HumanoidTarget, rotation_weight);
    add("HumanoidTarget", sizeof(HumanoidTarget), fields);
  }
  {
    py::dict fields;
    CROWDIK_FIELD(GroundState, pelvis_offset);
    CROWDIK_FIELD(GroundState, foot_offset);
    CROWDIK_FIELD(GroundState, foot_tilt_x);
    CROWDIK_FIELD(GroundState, foot_tilt_z);
    add("GroundState", sizeof(GroundState), fields);
  }
  {
    py::dict fields;
    CROWDIK_FIELD(HumanoidStatus, flags);
    CROWDIK_FIELD(HumanoidStatus, state);
    add("HumanoidStatus", sizeof(HumanoidStatus), fields);
  }
#undef CROWDIK_FIELD
  return layout;
}

template <typename T>
py::bytes Bytes(const T& record) {
  return py::bytes(reinterpret_cast<const char*>(&record), sizeof(T));
}

// Each record type's C++ default ({}), as bytes.
py::dict Defaults() {
  py::dict defaults;
  defaults["Chain"] = Bytes(Chain{});
  defaults["Joint"] = Bytes(Joint{});
  defaults["JointLimit"] = Bytes(JointLimit{});
  defaults["JointPose"] = Bytes(JointPose{});
  defaults["ChainStatus"] = Bytes(ChainStatus{});
  defaults["Humanoid"] = Bytes(Humanoid{});
  defaults["HumanoidTarget"] = Bytes(HumanoidTarget{});
  defaults["GroundState"] = Bytes(GroundState{});
  defaults["HumanoidStatus"] = Bytes(HumanoidStatus{});
  return defaults;
}

glm::vec3 Vec3(const py::sequence& v, const char* argument) {
  if (py::len(v) != 3) Refuse(std::string(argument) + ": expected 3 numbers");
  return {v[0].cast<float>(), v[1].cast<float>(), v[2].cast<float>()};
}

// One JointLimit record as a numpy array of one.
py::array OneLimit(const JointLimit& limit) {
  py::array array = NewRecords<JointLimit>({1});
  *static_cast<JointLimit*>(array.mutable_data()) = limit;
  return array;
}

py::object Value(std::uint32_t v) { return py::int_(v); }
py::object Value(float v) { return py::float_(v); }
py::object Value(const glm::vec3& v) { return py::make_tuple(v.x, v.y, v.z); }
py::object Value(const glm::quat& q) { return py::make_tuple(q.x, q.y, q.z, q.w); }
py::object Value(const float (&v)[CROWDIK_MAX_LEGS]) {
  return py::make_tuple(v[0], v[1], v[2], v[3]);
}
py::object Value(const GroundState& s);

#define CROWDIK_READ(field) d[#field] = Value(r.field)
py::dict Read(const Chain& r) {
  py::dict d;
  CROWDIK_READ(joint_offset), CROWDIK_READ(joint_count), CROWDIK_READ(effector);
  CROWDIK_READ(max_iterations), CROWDIK_READ(target_position_ws), CROWDIK_READ(tolerance);
  CROWDIK_READ(target_rotation_ws), CROWDIK_READ(orientation_weight);
  CROWDIK_READ(pole_direction_ws), CROWDIK_READ(pole_weight);
  CROWDIK_READ(root_parent_rotation_ws), CROWDIK_READ(ik_weight);
  return d;
}
py::dict Read(const Joint& r) {
  py::dict d;
  CROWDIK_READ(position_ws), CROWDIK_READ(rotation_ws), CROWDIK_READ(orientation_weight);
  CROWDIK_READ(limit);
  return d;
}
py::dict Read(const JointLimit& r) {
  py::dict d;
  CROWDIK_READ(type), CROWDIK_READ(axis_ls), CROWDIK_READ(reference_ls);
  CROWDIK_READ(hinge_min_cos), CROWDIK_READ(hinge_min_sin), CROWDIK_READ(hinge_max_cos);
  CROWDIK_READ(hinge_max_sin), CROWDIK_READ(cone_cos), CROWDIK_READ(cone_sin);
  CROWDIK_READ(twist_min_half_cos), CROWDIK_READ(twist_min_half_sin);
  CROWDIK_READ(twist_max_half_cos), CROWDIK_READ(twist_max_half_sin);
  return d;
}
py::dict Read(const JointPose& r) {
  py::dict d;
  CROWDIK_READ(position_ws), CROWDIK_READ(rotation_ws);
  return d;
}
py::dict Read(const ChainStatus& r) {
  py::dict d;
  CROWDIK_READ(iterations), CROWDIK_READ(flags), CROWDIK_READ(distance);
  return d;
}
py::dict Read(const Humanoid& r) {
  py::dict d;
  CROWDIK_READ(root_position_ws), CROWDIK_READ(scale), CROWDIK_READ(root_rotation_ws);
  CROWDIK_READ(floor_y), CROWDIK_READ(ground_weight), CROWDIK_READ(dt);
  return d;
}
py::dict Read(const HumanoidTarget& r) {
  py::dict d;
  CROWDIK_READ(position_ws), CROWDIK_READ(weight), CROWDIK_READ(rotation_ws);
  CROWDIK_READ(rotation_weight);
  return d;
}
py::dict Read(const GroundState& r) {
  py::dict d;
  CROWDIK_READ(pelvis_offset), CROWDIK_READ(foot_offset), CROWDIK_READ(foot_tilt_x);
  CROWDIK_READ(foot_tilt_z);
  return d;
}
py::dict Read(const HumanoidStatus& r) {
  py::dict d;
  CROWDIK_READ(flags), CROWDIK_READ(state);
  return d;
}
#undef CROWDIK_READ
py::object Value(const GroundState& s) { return Read(s); }

// Each record of the array read field by field as the C++ members: the round trip of the tests
// (tests/python/test_records.py).
template <typename T>
py::list ReadAll(const py::handle& array) {
  py::list out;
  for (const T& record : Records<T>(array, "records", false)) out.append(Read(record));
  return out;
}

py::list ReadFields(const std::string& name, const py::handle& array) {
  if (name == "Chain") return ReadAll<Chain>(array);
  if (name == "Joint") return ReadAll<Joint>(array);
  if (name == "JointLimit") return ReadAll<JointLimit>(array);
  if (name == "JointPose") return ReadAll<JointPose>(array);
  if (name == "ChainStatus") return ReadAll<ChainStatus>(array);
  if (name == "Humanoid") return ReadAll<Humanoid>(array);
  if (name == "HumanoidTarget") return ReadAll<HumanoidTarget>(array);
  if (name == "GroundState") return ReadAll<GroundState>(array);
  if (name == "HumanoidStatus") return ReadAll<HumanoidStatus>(array);
  Refuse("no record type is named " + name);
}

}  // namespace

void BindRecords(py::module_& m) {
  m.def("_layout", &Layout,
        "Each record type's (sizeof, {field: offsetof}) as the C++ compiler lays it out.");
  m.def("_defaults", &Defaults, "Each record type's C++ default ({}) as bytes.");
  m.def("_read_fields", &ReadFields, py::arg("name"), py::arg("records"),
        "Each record read member by member by the C++ side, as dicts.");
  m.def("_register_dtypes", [](const py::dict& dtypes) {
    for (const auto& [name, dtype] : dtypes)
      RegisterDtype(name.cast<std::string>(), py::reinterpret_borrow<py::object>(dtype));
  });
  m.def(
      "hinge_limit",
      [](const py::sequence& axis, const py::sequence& reference, float min_angle,
         float max_angle) {
        return OneLimit(HingeLimit(Vec3(axis, "axis_ls"), Vec3(reference, "reference_ls"),
                                   min_angle, max_angle));
      },
      py::arg("axis_ls"), py::arg("reference_ls"), py::arg("min_angle"), py::arg("max_angle"),
      "A hinge about axis_ls (unit, in the parent's frame), angle 0 along reference_ls, bending\n"
      "min_angle to max_angle radians counter-clockwise: one crowdik.JointLimit record in an\n"
      "array of one (crowdik::HingeLimit).");
  m.def(
      "cone_limit",
      [](const py::sequence& axis, float half_angle) {
        return OneLimit(ConeLimit(Vec3(axis, "axis_ls"), half_angle));
      },
      py::arg("axis_ls"), py::arg("half_angle"),
      "A cone of half_angle radians about axis_ls: one crowdik.JointLimit record in an array of\n"
      "one (crowdik::ConeLimit).");
  m.def(
      "twist_limit",
      [](const py::handle& limit, float min_angle, float max_angle) {
        const std::span<JointLimit> records = Records<JointLimit>(limit, "limit", false);
        if (records.size() != 1) Refuse("limit: expected one crowdik.JointLimit record");
        return OneLimit(TwistLimit(records[0], min_angle, max_angle));
      },
      py::arg("limit"), py::arg("min_angle"), py::arg("max_angle"),
      "`limit` (an array of one crowdik.JointLimit) with a twist range of min_angle to\n"
      "max_angle radians about its bone added (crowdik::TwistLimit).");
}

}  // namespace crowdik::python
