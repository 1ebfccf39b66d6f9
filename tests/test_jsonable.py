"""The one NaN -> None conversion for JSON (fruitarm.jsonable)."""

import json
import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import array_shapes, arrays

from fruitarm.jsonable import finite_or_none


@given(arrays(np.float64, array_shapes(min_dims=0, max_dims=3, max_side=4)))
def test_finite_values_kept_the_rest_none_and_the_shape_as_nested_lists(a):
    out = finite_or_none(a)
    json.dumps(out, allow_nan=False)  # valid strict JSON
    back = np.array(out, dtype=object).reshape(a.shape) if a.ndim else np.array(out, dtype=object)
    for x, y in zip(np.ravel(a), np.ravel(back)):
        assert (y is None) == (not math.isfinite(x))
        if y is not None:
            assert y == x


@given(st.floats(allow_nan=True, allow_infinity=True), st.integers(0, 6))
def test_rounding_is_pythons(x, digits):
    y = finite_or_none(x, digits)
    assert y is None if not math.isfinite(x) else y == round(x, digits)
