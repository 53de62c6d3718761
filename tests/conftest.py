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
