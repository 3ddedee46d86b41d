"""leg/tests/data/math_reference.txt is what math_reference.py writes: the
table leg/tests/math_accuracy.rs holds quadleg_leg::math to is not stale."""

import math_reference


def test_the_math_reference_table_is_current():
    assert math_reference.TABLE.read_text() == math_reference.lines(), (
        "leg/tests/data/math_reference.txt is stale: run `python tests/python/math_reference.py`"
    )
