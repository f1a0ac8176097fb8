"""The data checks of the committed results: every test file in this folder is run by
`make check-results` (tests/check_results.sh) and not by `make test`, which ignores the folder.

A check that re-reads or re-runs every committed result under results/ goes here, in a file whose
name no other test file under tests/ has (pytest imports them by their base name).  Each test
collected here is marked `results_data`, so `pytest -m results_data` / `-m "not results_data"`
select or leave out the same tests anywhere."""

from __future__ import annotations

from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


@pytest.hookimpl(tryfirst=True)   # before -m selects on the markers
def pytest_collection_modifyitems(items):
    for item in items:
        if HERE in Path(item.path).resolve().parents:
            item.add_marker(pytest.mark.results_data)
