"""The figure cache of the interactive page's static sliders (rcmodel.apps.figure_cache)."""

import plotly.graph_objects as go
import pytest

from rcmodel.apps import figure_cache


@pytest.fixture()
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv(figure_cache.CACHE_ENV, str(tmp_path / "cache"))
    return tmp_path / "cache"


def _builder(calls, y):
    def build():
        calls.append(y)
        return go.Figure(go.Scatter(x=[0, 1, 2], y=y, name="curve"), layout={"title": "t"})
    return build


def test_second_call_loads_the_same_figure_without_building(cache):
    calls = []
    first = figure_cache.cached_figure("demo", _builder(calls, [1.5, 2.5, 0.25]), "in", (1, 2))
    second = figure_cache.cached_figure("demo", _builder(calls, [9, 9, 9]), "in", (1, 2))
    assert calls == [[1.5, 2.5, 0.25]]              # built once
    assert list(second.data[0].y) == [1.5, 2.5, 0.25]
    assert second.to_plotly_json() == first.to_plotly_json()
    assert len(list(cache.glob("demo-*.json"))) == 1


def test_other_inputs_or_other_code_give_another_key(cache, monkeypatch):
    calls = []
    figure_cache.cached_figure("demo", _builder(calls, [1, 2, 3]), "a")
    figure_cache.cached_figure("demo", _builder(calls, [4, 5, 6]), "b")
    assert len(calls) == 2
    before = figure_cache.cache_path("demo", "a")
    monkeypatch.setattr(figure_cache, "package_fingerprint", lambda: "changed code")
    assert figure_cache.cache_path("demo", "a") != before


def test_unreadable_entry_is_rebuilt_and_unwritable_folder_still_gives_the_figure(cache, tmp_path,
                                                                                 monkeypatch):
    calls = []
    path = figure_cache.cache_path("demo", "x")
    path.parent.mkdir(parents=True)
    path.write_text("{not json", encoding="utf-8")
    fig = figure_cache.cached_figure("demo", _builder(calls, [1, 2, 3]), "x")
    assert calls and list(fig.data[0].y) == [1, 2, 3]
    blocker = tmp_path / "file"
    blocker.write_text("", encoding="utf-8")
    monkeypatch.setenv(figure_cache.CACHE_ENV, str(blocker / "sub"))   # a file in the way
    fig = figure_cache.cached_figure("demo", _builder(calls, [7, 8, 9]), "y")
    assert list(fig.data[0].y) == [7, 8, 9]
