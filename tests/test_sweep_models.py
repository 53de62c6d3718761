"""``rcmodel sweep --model paper|cycle|both``: the push-recovery model beside the paper's (issue 13, item 9).

* the result's ``cycle`` key holds what the model functions give when called directly;
* ``--model paper`` is the paper's result and report alone: no ``cycle`` key, no cycle cell, no
  ``cycle_*`` column, and the same paper numbers as ``--model both``;
* a bad ``--model`` is one line and exit 2, before anything runs.

Byte-identical reruns with both models are checked by test_sweep_batch (its sweeps use the default,
``both``).
"""

from __future__ import annotations

import json

import nbformat
import pytest

from rcmodel import io
from rcmodel.apps import sweep
from rcmodel.errors import InputError
from rcmodel.inputs.config import load
from rcmodel.model.body import resistance
from rcmodel.model.paper import longdist
from rcmodel.model.push import cruise
from rcmodel.model.push import seat as push_seat
from rcmodel.model.push import sprint as push_sprint
from rcmodel.report import markdown, notebook, tables
from rcmodel.studies.athlete import athlete_result, models_of
from test_sweep import athlete_file, rcmodel, snapshot


@pytest.fixture(scope="module")
def paper_athlete():
    return load(None, None)


@pytest.fixture(scope="module")
def both(paper_athlete):
    return athlete_result(*paper_athlete, quick=True, model="both")


def _close(a, b):
    assert a == pytest.approx(b, rel=1e-6, abs=1e-6)


def test_cycle_key_equals_the_model_functions_called_directly(paper_athlete, both):
    setup, params = paper_athlete
    cyc = both["push"]
    sx, sy = (v / 1000 for v in setup.seat.shoulder_mm)
    direct = cruise.cruise(setup, params, sx, sy).at()
    assert cyc["at_shoulder"]["shoulder_mm"] == list(setup.seat.shoulder_mm)
    for key in ("v_mean_m_s", "push_frequency_hz", "relative_push_time", "catch_deg",
                "release_deg", "contact_arc_deg", "speed_min_m_s", "speed_max_m_s",
                "force_effectiveness", "work_per_push_J"):
        _close(cyc["at_shoulder"][key], direct[key])
    for joint in ("shoulder", "elbow"):
        _close(cyc["at_shoulder"]["peak_joint_speed_deg_s"][joint],
               direct["peak_joint_speed_deg_s"][joint])
    opt = push_seat.optimise(setup, params, steps_mm=(50.0, 10.0), refine=False).to_dict()
    assert cyc["optimum"]["shoulder_mm"] == pytest.approx(opt["shoulder_mm"], abs=1e-6)
    _close(cyc["optimum"]["v_mean_m_s"], opt["v_mean_m_s"])
    assert cyc["optimum"]["at_edge"] is opt["at_edge"]
    px, py = (v / 1000 for v in setup.seat.pelvis_mm)
    race = push_sprint.simulate(setup, params, px, py)
    assert race.ok
    for key in ("t_100m_s", "v_finish_m_s", "push_frequency_hz"):
        _close(cyc["sprint"][key], race.summary[key])
    assert cyc["sprint"]["pushes"] == race.summary["pushes"]
    assert cyc["sprint_optimised"] is False


def test_paper_column_of_the_comparison_is_the_paper_models_numbers(paper_athlete, both):
    setup, params = paper_athlete
    sx, sy = (v / 1000 for v in setup.seat.shoulder_mm)
    v = float(longdist.max_speed(setup, params, sx, sy).v_max_m_s)
    _close(both["long"]["seat"]["v_max_m_s"], v)
    # one push per wheel revolution: v / (pi D_wheel)
    d_m = 3.141592653589793 * setup.chair.wheel_diameter_mm / 1000
    _close(both["push"]["paper_model"]["seat_push_frequency_hz"], v / d_m)
    assert resistance.cycle_distance_m(setup) == pytest.approx(d_m)
    md = markdown.report_markdown(both, "push")
    assert md.splitlines()[0] == "| quantity | paper model | push-recovery model |"
    assert f"{v:.3f}" in md and f"{both['push']['at_shoulder']['v_mean_m_s']:.3f}" in md
    assert "pelvis search is not run" in md


def test_paper_model_alone_is_the_both_result_without_its_cycle_key(paper_athlete, both):
    paper = athlete_result(*paper_athlete, quick=True, model="paper")
    assert models_of(paper) == ("paper",) and models_of(both) == ("paper", "push")
    assert io.canonical_json(paper) == io.canonical_json(
        {k: v for k, v in both.items() if k != "push"})
    row = tables.summary_row(paper)
    assert not any(k.startswith("cycle_") for k in row)
    push_row = tables.summary_row(both)
    assert push_row["push_best_v_mean_m_s"] == both["push"]["optimum"]["v_mean_m_s"]
    assert {k: push_row[k] for k in row} == row


def test_cycle_model_alone_has_no_paper_keys_and_a_summary_row(paper_athlete):
    cyc = athlete_result(*paper_athlete, quick=True, model="push")
    assert models_of(cyc) == ("push",) and "long" not in cyc and "sprint" not in cyc
    assert "paper_model" not in cyc["push"]
    row = tables.summary_row(cyc)
    assert row["push_seat_v_mean_m_s"] == cyc["push"]["at_shoulder"]["v_mean_m_s"]
    md = markdown.report_markdown(cyc, "push")
    assert md.splitlines()[0] == "| quantity | push-recovery model |"
    index = markdown.index_md([row], [], "literature", [])
    assert "push-recovery v_mean, best shoulder [m/s]" in index


def test_select_models_drops_the_other_models_cells_and_their_tags():
    tpl = nbformat.read(str(notebook.TEMPLATE), as_version=4)
    tagged = {m: [c.id for c in tpl.cells if f"model-{m}" in c.metadata.get("tags", [])]
              for m in ("paper", "push")}
    assert tagged["paper"] and tagged["push"]
    for models in [("paper",), ("push",), ("paper", "push")]:
        nb = nbformat.read(str(notebook.TEMPLATE), as_version=4)
        notebook.select_models(nb, models)
        ids = [c.id for c in nb.cells]
        for m, cells in tagged.items():
            assert all((i in ids) == (m in models) for i in cells), (models, m)
        assert not any(t.startswith("model-") for c in nb.cells for t in c.metadata.get("tags", []))
        untagged = [c.id for c in tpl.cells if not any(
            t.startswith("model-") for t in c.metadata.get("tags", []))]
        assert [i for i in ids if i in untagged] == untagged


@pytest.mark.parametrize("bad", ["papr", "", "both,cycle"])
def test_bad_model_is_an_input_error_before_anything_runs(tmp_path, bad):
    with pytest.raises(InputError, match="--model"):
        sweep.run([str(tmp_path / "missing.yaml")], tmp_path / "out", model=bad, progress=False)
    assert not (tmp_path / "out").exists()
    with pytest.raises(InputError, match="allowed paper, push, both"):
        athlete_result(*load(None, None), model=bad)


@pytest.mark.slow
def test_bad_model_on_the_command_line_is_one_line_exit_2(tmp_path):
    run = rcmodel("sweep", "x.yaml", "--out", tmp_path / "out", "--model", "nope", cwd=tmp_path)
    assert run.returncode == 2
    lines = [ln for ln in run.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "--model" in lines[0] and "nope" in lines[0], run.stderr
    assert not (tmp_path / "out").exists()


@pytest.fixture(scope="module")
def model_runs(tmp_path_factory):
    """One small athlete swept with --model paper, without the flag (both), and --model push."""
    root = tmp_path_factory.mktemp("models")
    athlete_file(root, "ann", "Ann")
    runs, snaps = {}, {}
    for model in ("paper", "default", "push"):
        flag = [] if model == "default" else ["--model", model]
        out = root / model
        runs[model] = rcmodel("sweep", "ann.yaml", "--out", out, "--quick", "--no-progress", *flag,
                              cwd=root, timeout=300)
        snaps[model] = snapshot(out)
    return {"root": root, "runs": runs, "snaps": snaps}


@pytest.mark.slow
def test_sweep_results_per_model(model_runs):
    for run in model_runs["runs"].values():
        assert run.returncode == 0, run.stderr
    snaps = model_runs["snaps"]
    both = json.loads(snaps["default"]["ann.json"])
    paper = snaps["paper"]["ann.json"]
    assert paper == io.canonical_json({k: v for k, v in both.items() if k != "push"}).encode()
    cyc = json.loads(snaps["push"]["ann.json"])
    assert cyc["push"] == {k: v for k, v in both["push"].items() if k != "paper_model"}
    header = {m: snaps[m]["summary.csv"].decode().splitlines()[0].split(",") for m in snaps}
    assert not any(c.startswith("cycle_") for c in header["paper"])
    assert header["default"] == header["paper"] + tables.PUSH_SUMMARY_COLUMNS


@pytest.mark.slow
def test_paper_report_has_no_cycle_cell_and_both_reports_show_the_cycle(model_runs):
    snaps = model_runs["snaps"]
    nbs = {m: nbformat.reads(snaps[m]["ann.ipynb"].decode(), as_version=4) for m in snaps}
    ids = {m: [c.id for c in nb.cells] for m, nb in nbs.items()}
    assert not any(i.startswith("cycle-") for i in ids["paper"])
    # the paper's cells, in order, with the same sources in both reports
    paper_cells = [(c.id, c.source) for c in nbs["paper"].cells if c.id != "injected-parameters"]
    assert [(c.id, c.source) for c in nbs["default"].cells
            if (c.id, c.source) in paper_cells] == paper_cells
    for m in ("default", "push"):
        figures = [o for c in nbs[m].cells if c.id == "cycle-speed" for o in c.outputs
                   if "application/vnd.plotly.v1+json" in o.get("data", {})]
        assert len(figures) == 1, m
        assert not any(o.get("output_type") == "error" for c in nbs[m].cells
                       for o in c.get("outputs", []))
    for nb in nbs.values():
        assert not any(t.startswith("model-") for c in nb.cells for t in c.metadata.get("tags", []))
    tpl = nbformat.read(str(notebook.TEMPLATE), as_version=4)
    paper_only = [c.id for c in tpl.cells if "model-paper" in c.metadata.get("tags", [])]
    assert paper_only and not any(i in ids["push"] for i in paper_only)
    assert all(i in ids["default"] for i in paper_only)
    assert "push-recovery v_mean" in snaps["default"]["index.md"].decode()
