"""crowdik: FABRIK inverse kinematics for whole crowds, from Python.

The C++ library's records (crowdik/layout.h) are numpy structured arrays of the same bytes:
the dtypes Chain, Joint, JointLimit, JointPose, ChainStatus, Humanoid, HumanoidTarget,
GroundState and HumanoidStatus, checked against the compiler's sizeof and offsetof at import.
Arrays go to the solvers as they are, with nothing copied in or out.

    crowdik.cpu.solve, crowdik.cpu.solve_humanoids     the CPU reference
    crowdik.vk.Context, .ChainSolver, .HumanoidSolver  the Vulkan kernels (same bits on lavapipe)
    crowdik.load_rig, load_character, load_terrain,
    load_scene, run_scene                              files in, a scene's run out
    crowdik.dataset.generate                           scenes in bulk, on Dask
    crowdik.records, chains_from_positions             arrays for the common case

Every failure raises crowdik.Error, with .code and .sentence. docs/PYTHON.md.
"""

import numpy as np

from . import _crowdik
from ._crowdik import (
    Error,
    Rig,
    Terrain,
    Character,
    HumanoidSession,
    Scene,
    default_rig,
    load_rig,
    load_terrain,
    load_character,
    load_scene,
    run_scene,
    hinge_limit,
    cone_limit,
    twist_limit,
)

__version__ = _crowdik.__version__

_VEC3 = (np.float32, (3,))
_QUAT = (np.float32, (4,))  # x, y, z, w
_F4 = np.float32
_U4 = np.uint32

# Each record's fields in layout.h's order: every one is made of 4-byte scalars, so each field
# starts where the one before it ends, and the import checks that the compiler agrees.
_FIELDS = {
    "Chain": [("joint_offset", _U4), ("joint_count", _U4), ("effector", _U4),
              ("max_iterations", _U4), ("target_position_ws", _VEC3), ("tolerance", _F4),
              ("target_rotation_ws", _QUAT), ("orientation_weight", _F4),
              ("pole_direction_ws", _VEC3), ("pole_weight", _F4),
              ("root_parent_rotation_ws", _QUAT), ("ik_weight", _F4)],
    "Joint": [("position_ws", _VEC3), ("rotation_ws", _QUAT), ("orientation_weight", _F4),
              ("limit", _U4)],
    "JointLimit": [("type", _U4), ("axis_ls", _VEC3), ("reference_ls", _VEC3),
                   ("hinge_min_cos", _F4), ("hinge_min_sin", _F4), ("hinge_max_cos", _F4),
                   ("hinge_max_sin", _F4), ("cone_cos", _F4), ("cone_sin", _F4),
                   ("twist_min_half_cos", _F4), ("twist_min_half_sin", _F4),
                   ("twist_max_half_cos", _F4), ("twist_max_half_sin", _F4)],
    "JointPose": [("position_ws", _VEC3), ("rotation_ws", _QUAT)],
    "ChainStatus": [("iterations", _U4), ("flags", _U4), ("distance", _F4)],
    "Humanoid": [("root_position_ws", _VEC3), ("scale", _F4), ("root_rotation_ws", _QUAT),
                 ("floor_y", (np.float32, (4,))), ("ground_weight", _F4), ("dt", _F4)],
    "HumanoidTarget": [("position_ws", _VEC3), ("weight", _F4), ("rotation_ws", _QUAT),
                       ("rotation_weight", _F4)],
    "GroundState": [("pelvis_offset", _F4), ("foot_offset", (np.float32, (4,))),
                    ("foot_tilt_x", (np.float32, (4,))), ("foot_tilt_z", (np.float32, (4,)))],
}
_DTYPES = {name: np.dtype(fields) for name, fields in _FIELDS.items()}
_DTYPES["HumanoidStatus"] = np.dtype([("flags", _U4), ("state", _DTYPES["GroundState"])])


def _check_layout():
    """Refuses to import when a dtype's bytes differ from the C++ record's."""
    for name, (size, offsets) in _crowdik._layout().items():
        dtype = _DTYPES[name]
        mine = {field: dtype.fields[field][1] for field in dtype.names}
        if dtype.itemsize != size or mine != offsets:
            raise ImportError(
                f"crowdik.{name}: the dtype's layout (size {dtype.itemsize}, offsets {mine}) is "
                f"not the C++ record's (size {size}, offsets {offsets})")


_check_layout()
_crowdik._register_dtypes(_DTYPES)
_DEFAULTS = {name: np.frombuffer(data, _DTYPES[name])[0]
             for name, data in _crowdik._defaults().items()}

Chain = _DTYPES["Chain"]
Joint = _DTYPES["Joint"]
JointLimit = _DTYPES["JointLimit"]
JointPose = _DTYPES["JointPose"]
ChainStatus = _DTYPES["ChainStatus"]
Humanoid = _DTYPES["Humanoid"]
HumanoidTarget = _DTYPES["HumanoidTarget"]
GroundState = _DTYPES["GroundState"]
HumanoidStatus = _DTYPES["HumanoidStatus"]

# layout.h's flag bits.
STATUS_REACHED, STATUS_UNREACHABLE, STATUS_LIMITED, STATUS_INVALID = 1, 2, 4, 8
HUMANOID_INVALID, HUMANOID_OFF_TERRAIN, HUMANOID_STEP_TOO_HIGH = 1, 2, 4
HUMANOID_FOOT_OFF_GROUND, HUMANOID_FOOT_UNREACHED = 8, 16
NO_LIMIT = 0xFFFFFFFF

from . import cpu, vk  # noqa: E402  (they need the dtypes registered)


def records(dtype, shape):
    """A new array of `shape` records of `dtype` (crowdik.Chain, ...), each the C++ default:
    a default Chain is valid (16 iterations to 0.1 mm, no pole, full IK weight), a default
    Joint has the unit rotation and no limit."""
    for name, known in _DTYPES.items():
        if np.dtype(dtype) == known:
            return np.full(shape, _DEFAULTS[name], dtype=known)
    raise Error(f"dtype: {dtype} is not a crowdik record type")


def _finite_floats(array, argument, shape_text):
    a = np.asarray(array)
    if a.dtype.kind not in "fiu":
        raise _refuse(f"{argument}: expected numbers {shape_text}, got dtype {a.dtype}")
    a = a.astype(np.float32)
    if not np.all(np.isfinite(a)):
        raise _refuse(f"{argument}: holds a NaN or an infinity")
    return a


def _refuse(sentence):
    error = Error(sentence)
    error.code, error.sentence, error.vk_result = "invalid_input", sentence, 0
    return error


def chains_from_positions(positions, targets, **fields):
    """Chains and joints for the common case: `positions` (chains, joints, 3), each chain's
    joints root first, and `targets` (chains, 3), where each chain's tip should go. Every
    chain's effector is its tip; `fields` set any other Chain field for all of them
    (max_iterations=32, pole_direction_ws=(0, 0, 1), pole_weight=1, ...).
    Returns (chains, joints), crowdik.Chain and crowdik.Joint records."""
    p = _finite_floats(positions, "positions", "(chains, joints, 3)")
    if p.ndim != 3 or p.shape[2] != 3 or p.shape[1] < 2:
        raise _refuse(f"positions: expected shape (chains, joints >= 2, 3), got {p.shape}")
    t = _finite_floats(targets, "targets", "(chains, 3)")
    if t.shape != (p.shape[0], 3):
        raise _refuse(f"targets: expected shape ({p.shape[0]}, 3), got {t.shape}")
    n, j = p.shape[0], p.shape[1]
    joints = records(Joint, n * j)
    joints["position_ws"] = p.reshape(n * j, 3)
    chains = records(Chain, n)
    chains["joint_offset"] = np.arange(n, dtype=np.uint32) * j
    chains["joint_count"] = j
    chains["effector"] = j - 1
    chains["target_position_ws"] = t
    for name, value in fields.items():
        if name not in Chain.names:
            raise _refuse(f"{name}: not a field of crowdik.Chain ({', '.join(Chain.names)})")
        chains[name] = value
    return chains, joints


def pose_positions(poses):
    """The positions (..., 3) of an array of crowdik.JointPose records, as a view."""
    return poses["position_ws"]
