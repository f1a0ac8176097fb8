"""pytest set-up for the LAMMPS tests: the environment of build/env.sh, and the order of the files."""

import pytest

from lammps_helpers import close_all, new_lammps

# The files that take longest (pytest --durations on 2 cores), run first: make test spreads whole
# files over pytest-xdist's workers (--dist loadfile, so a module's fixtures run once), and a long
# file started last would leave the other worker idle at the end.  Every other file keeps its place.
SLOW_FIRST = ("test_reproduce.py", "test_decks.py", "test_scene_peers.py", "test_bad_input.py",
              "test_wall_luding.py", "test_pair_luding.py", "test_liggghts.py", "test_drivers.py")


def pytest_collection_modifyitems(items):
    rank = {name: i for i, name in enumerate(SLOW_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(SLOW_FIRST)))   # stable: order kept within a file


@pytest.fixture
def lmp():
    yield new_lammps()


@pytest.fixture(autouse=True)
def _close_lammps_instances():
    # one LAMMPS with plugins at a time per process: a failed test must not leave
    # its instance open for the next
    yield
    close_all()
