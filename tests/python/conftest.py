"""Fixtures of the Python module's tests (problems.py): each problem's environment is built once
per session."""
import pytest

import rearrange
from problems import CACHE, GRID_4, cycle_problem


@pytest.fixture(scope="session")
def tabletop():
    """grid_tabletop_4 with its environment built."""
    problem = rearrange.Problem.load(GRID_4, cache_dir=CACHE)
    problem.prepare()
    return problem


@pytest.fixture(scope="session")
def solved(tabletop):
    """A solve of grid_tabletop_4 by Bi-RRT(fmRS)."""
    return rearrange.solve(tabletop, "birrt-fmrs", time_limit=30, seed=1, improve=2)


@pytest.fixture(scope="session")
def cycle():
    problem = cycle_problem()
    problem.prepare()
    return problem
