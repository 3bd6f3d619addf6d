"""Executor semantics on hand-made probabilities."""

import numpy as np
import pytest

from hiviscont.concepts.executor import ProgramExecutor
from hiviscont.concepts.program import Program, Step, count_program, exist_program

PROBS = {"red": np.array([0.9, 0.1, 0.8]), "cube": np.array([0.95, 0.9, 0.2]),
         "blue": np.array([0.05, 0.85, 0.1])}
TYPES = {"red": "color", "blue": "color", "cube": "object"}


def run(program):
    return ProgramExecutor(lambda c: PROBS[c], 3, TYPES).run(program)


def test_exist_count_and_query():
    assert run(exist_program("red", "cube")).value == "yes"
    assert run(exist_program("blue", "red")).value == "no"
    assert run(count_program("red")).value == "2"
    query = Program((Step("scene"), Step("filter", ("blue",), (0,)), Step("unique", (), (1,)),
                     Step("query", ("color",), (2,))))
    assert run(query).value == "blue"


def test_intersect_and_union():
    union = Program((Step("scene"), Step("filter", ("red",), (0,)), Step("filter", ("blue",), (0,)),
                     Step("union", (), (1, 2)), Step("count", (), (3,))))
    assert run(union).value == "3"
    inter = Program((Step("scene"), Step("filter", ("red",), (0,)), Step("filter", ("cube",), (0,)),
                     Step("intersect", (), (1, 2)), Step("count", (), (3,))))
    assert run(inter).value == "1"


def test_query_without_unique_is_an_error():
    with pytest.raises(ValueError):
        run(Program((Step("scene"), Step("query", ("color",), (0,)))))
