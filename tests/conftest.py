"""pytest set-up for the LAMMPS tests: the environment of build/env.sh."""

import pytest

from lammps_helpers import close_all, new_lammps


@pytest.fixture
def lmp():
    yield new_lammps()


@pytest.fixture(autouse=True)
def _close_lammps_instances():
    # one LAMMPS with plugins at a time per process: a failed test must not leave
    # its instance open for the next
    yield
    close_all()
