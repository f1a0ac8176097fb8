"""pytest set-up for the LAMMPS tests: the environment of build/env.sh."""

import pytest

from lammps_helpers import new_lammps


@pytest.fixture
def lmp():
    instance = new_lammps()
    yield instance
    instance.close()
