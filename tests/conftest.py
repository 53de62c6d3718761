"""Shared fixtures: the paper's dataset and the default parameter set."""

import pytest

from rcmodel.inputs.config import load


@pytest.fixture(scope="session")
def paper():
    """(setup, params) for data/athletes/paper.yaml under the literature parameters."""
    return load()


def write(path, text):
    path.write_text(text, encoding="utf-8")
    return path


#: Module fixtures that take seconds (sweeps, calibrations): under ``pytest -n 2 --dist loadgroup``
#: (make slow) every test that uses one runs on the same worker, so each runs once per session.
_SHARED_FIXTURES = ("squad", "two_runs", "model_runs", "calibrated", "paper_study", "race")


def pytest_collection_modifyitems(config, items):
    for item in items:
        shared = [f for f in _SHARED_FIXTURES if f in getattr(item, "fixturenames", ())]
        if shared:
            item.add_marker(pytest.mark.xdist_group(f"{item.module.__name__}:{shared[0]}"))
