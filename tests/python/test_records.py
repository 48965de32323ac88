"""The records as numpy arrays (python/crowdik/__init__.py, python/src/records.cpp): the same
bytes as the C++ records, every field read back by the C++ side; the builders' refusals."""

import numpy as np
import pytest

import crowdik
from crowdik import _crowdik

RECORDS = ["Chain", "Joint", "JointLimit", "JointPose", "ChainStatus", "Humanoid",
           "HumanoidTarget", "GroundState", "HumanoidStatus"]


def filled(dtype, count, rng):
    """`count` records whose every scalar is distinct: floats and whole numbers drawn apart."""
    array = np.zeros(count, dtype)
    words = array.view(np.uint32).reshape(count, -1)
    # Bits of floats in [1, 2) are valid floats and valid whole numbers alike.
    floats = rng.uniform(1.0, 2.0, words.shape).astype(np.float32)
    words[:] = floats.view(np.uint32)
    return array


def as_tuple(value):
    if isinstance(value, dict):
        return tuple(as_tuple(value[k]) for k in sorted(value))
    if isinstance(value, (tuple, list, np.ndarray)):
        return tuple(as_tuple(v) for v in value)
    if isinstance(value, np.void):
        return tuple(as_tuple(value[k]) for k in sorted(value.dtype.names))
    return value.item() if hasattr(value, "item") else value


@pytest.mark.parametrize("name", RECORDS)
def test_every_field_reads_back_in_cpp(name):
    dtype = getattr(crowdik, name)
    array = filled(dtype, 5, np.random.default_rng(7))
    cpp = _crowdik._read_fields(name, array)
    assert len(cpp) == 5
    for record, read in zip(array, cpp):
        assert sorted(read) == sorted(dtype.names)
        for field in dtype.names:
            assert as_tuple(read[field]) == as_tuple(record[field]), (name, field)


@pytest.mark.parametrize("name", RECORDS)
def test_dtype_is_the_cpp_layout(name):
    size, offsets = _crowdik._layout()[name]
    dtype = getattr(crowdik, name)
    assert dtype.itemsize == size
    assert {f: dtype.fields[f][1] for f in dtype.names} == offsets


def test_layout_check_refuses_a_wrong_dtype(monkeypatch):
    swapped = list(crowdik._FIELDS["Joint"])
    swapped[2], swapped[3] = swapped[3], swapped[2]  # limit before orientation_weight
    monkeypatch.setitem(crowdik._DTYPES, "Joint", np.dtype(swapped))
    with pytest.raises(ImportError, match="crowdik.Joint"):
        crowdik._check_layout()


def test_defaults_are_the_cpp_defaults():
    chain = crowdik.records(crowdik.Chain, 1)[0]
    assert (chain["joint_count"], chain["effector"], chain["max_iterations"]) == (2, 1, 16)
    assert chain["tolerance"] == np.float32(1e-4) and chain["ik_weight"] == 1.0
    assert tuple(chain["target_rotation_ws"]) == (0, 0, 0, 1)
    joint = crowdik.records(crowdik.Joint, 1)[0]
    assert joint["limit"] == crowdik.NO_LIMIT and tuple(joint["rotation_ws"]) == (0, 0, 0, 1)
    limit = crowdik.records(crowdik.JointLimit, 1)[0]
    assert limit["type"] == 0 and tuple(limit["axis_ls"]) == (0, 0, 1)


def test_limit_builders():
    hinge = crowdik.hinge_limit((0, 0, 1), (1, 0, 0), 0.0, 2.6)
    assert hinge.dtype == crowdik.JointLimit and hinge.shape == (1,)
    assert hinge[0]["type"] == 1
    assert np.isclose(hinge[0]["hinge_max_cos"], np.cos(2.6), atol=1e-6)
    twisted = crowdik.twist_limit(hinge, -0.5, 0.5)
    assert twisted[0]["type"] == 1 | 4
    assert np.isclose(twisted[0]["twist_max_half_sin"], np.sin(0.25), atol=1e-6)
    assert crowdik.cone_limit((0, 1, 0), 0.5)[0]["type"] == 2


def test_chains_from_positions():
    positions = np.zeros((3, 4, 3))
    positions[:, :, 0] = np.arange(4)
    chains, joints = crowdik.chains_from_positions(positions, np.ones((3, 3)), max_iterations=32)
    assert list(chains["joint_offset"]) == [0, 4, 8]
    assert set(chains["joint_count"]) == {4} and set(chains["effector"]) == {3}
    assert set(chains["max_iterations"]) == {32}
    assert joints.shape == (12,) and joints[5]["position_ws"][0] == 1.0


@pytest.mark.parametrize("positions, targets, argument", [
    (np.full((2, 3, 3), np.nan), np.zeros((2, 3)), "positions"),
    (np.zeros((2, 3, 3)), np.array([[0, 0, np.inf]] * 2), "targets"),
    (np.zeros((2, 3)), np.zeros((2, 3)), "positions"),
    (np.zeros((2, 1, 3)), np.zeros((2, 3)), "positions"),
    (np.zeros((2, 3, 3)), np.zeros((3, 3)), "targets"),
    (np.array([["a"]]), np.zeros((1, 3)), "positions"),
])
def test_chains_from_positions_refuses(positions, targets, argument):
    with pytest.raises(crowdik.Error) as refused:
        crowdik.chains_from_positions(positions, targets)
    assert refused.value.code == "invalid_input"
    assert refused.value.sentence.startswith(argument + ":")


def test_unknown_chain_field_is_refused():
    with pytest.raises(crowdik.Error, match="bend: not a field of crowdik.Chain"):
        crowdik.chains_from_positions(np.zeros((1, 2, 3)), np.zeros((1, 3)), bend=1)
