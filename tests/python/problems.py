"""The problems of the Python module's tests, on the tabletop; their environments are cached
where the CLI tests cache theirs (keyed by the files' contents, so sharing is safe)."""
import os
import pathlib
import tempfile

import rearrange

DATA = pathlib.Path(rearrange.data_dir())
CACHE = os.path.join(tempfile.gettempdir(), "rearrange_cli_test_cache")
TABLETOP = str(DATA / "scenes" / "tabletop.json")
GRID_4 = str(DATA / "problems" / "grid_tabletop_4.json")


def cycle_problem():
    """Twelve cylinders on a grid, each going to the next one's start: one cycle, so every
    object waits on another. Bi-RRT over pick-and-place does not solve it in minutes."""
    cells = [(x, y) for x in (0.50, 0.61, 0.72) for y in (0.06, 0.17, 0.28, 0.39)]
    objects = [rearrange.Object(f"c{i}", "cylinder", cells[i], cells[(i + 1) % len(cells)])
               for i in range(len(cells))]
    return rearrange.Problem(TABLETOP, objects, name="cycle_12", cache_dir=CACHE)
