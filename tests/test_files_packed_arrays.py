"""navfw.arrays: packed arrays round-trip exactly, through the file and within the process."""

from __future__ import annotations

import json

import numpy as np
import pytest

from navfw.arrays import pack, unpack


@pytest.mark.parametrize("values,dtype", [
    (np.random.default_rng(0).random((40, 30)) < 0.3, None),
    (np.random.default_rng(1).normal(size=(1000, 2)), "float32"),
    (np.arange(12, dtype=np.int64).reshape(3, 4), "int32"),
    (np.empty((0, 2, 2)), "float32")])
def test_unpacking_in_process_gives_what_the_file_gives(values, dtype):
    packed = pack(values, dtype)
    from_file = unpack(json.loads(json.dumps(packed)))
    here = unpack(packed)
    assert here.dtype == from_file.dtype and here.shape == from_file.shape
    np.testing.assert_array_equal(here, from_file)
    np.testing.assert_array_equal(unpack(packed, dtype=float), unpack(json.loads(json.dumps(packed)), dtype=float))


def test_a_packed_form_does_not_follow_later_changes_of_its_array():
    values = np.zeros((5, 5), dtype=bool)
    packed = pack(values)
    values[2, 3] = True
    unpacked = unpack(packed)
    assert not unpacked.any()
    unpacked[0, 0] = True                      # nor does unpacking hand out the kept array
    assert not unpack(packed).any()
