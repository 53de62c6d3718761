"""The batch guarantees of ``rcmodel sweep`` (issue 16, items 4-7; issue 15, papermill; issue 17, Dask).

* every per-file failure is that athlete's one line and a ``failed`` row; only the sweep's own
  arguments stop it (exit 2, one line);
* names and user strings are escaped wherever they land (Markdown, MyST, HTML, notebook titles);
* reruns are byte-identical, notebooks included, with no machine path in any output;
* reports stand alone (plotly.js once per report), papermill users get typed parameters and
  relative paths against their folder;
* a Dask cluster gives the same bytes as local processes.

The sweep as a process (signals, an installed copy, an unreachable scheduler) is
``tests/test_sweep_processes.py``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

from rcmodel.apps import sweep
from rcmodel.errors import InputError
from rcmodel.figures.grid import grid_figure
from rcmodel.inputs.config import DEFAULT_ATHLETE
from rcmodel.report import markdown, names, notebook
from test_sweep import athlete_file, snapshot

ROOT = Path(__file__).resolve().parents[1]
HOSTILE = [
    "<script>alert('x')</script>",
    "```{include} /etc/passwd\n```",
    "{include}`/etc/passwd`",
    "Ann | Bee | <b>bold</b>",
    "[click](javascript:alert(1))",
    "$x^2$ & &amp; \\ back`tick",
    "- list\n# heading",
    "% a MyST comment",
    "1. ordered",
    ":::{note}\nfenced\n:::",
    "+++ block break",
]
#: A one-line hostile name (athlete files refuse names with line breaks).
EVE = "```{include} /etc/passwd``` | <i>x</i> {download}`a.csv`"


def rcmodel(*args, cwd: Path, timeout: float = 300, python: str = sys.executable, env=None):
    env = {**os.environ, "PYTHONIOENCODING": "utf-8", **(env or {})}
    return subprocess.run([python, "-m", "rcmodel.apps.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout, env=env)


def myst_tokens(text: str):
    """The tokens MyST (the book's parser, with the book's extensions) makes of ``text``."""
    from markdown_it.renderer import RendererHTML
    from myst_parser.config.main import MdParserConfig
    from myst_parser.parsers.mdit import create_md_parser

    config = MdParserConfig(enable_extensions={"amsmath", "colon_fence", "deflist", "dollarmath",
                                               "linkify", "substitution"})
    tokens = create_md_parser(config, RendererHTML).parse(text)
    flat = []
    for t in tokens:
        flat.append(t)
        flat.extend(t.children or [])
    return flat


_ACTIVE = {"html_inline", "html_block", "myst_role", "fence", "code_inline", "math_inline",
           "math_block", "link_open", "colon_fence", "myst_line_comment", "myst_block_break",
           "heading_open", "bullet_list_open", "ordered_list_open", "substitution_inline",
           "dl_open", "amsmath"}


# ---------------------------------------------------------------------------------------------
# Escaping (fast)
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", HOSTILE)
def test_md_text_makes_any_name_plain_text_for_myst(name):
    tokens = myst_tokens(markdown.md_text(name))
    assert not {t.type for t in tokens} & _ACTIVE
    shown = "".join(t.content for t in tokens if t.type == "text")
    assert shown == " ".join(name.split())


@pytest.mark.parametrize("name", HOSTILE)
def test_squad_page_keeps_a_hostile_name_in_its_cell(name):
    rows = [{"athlete": name, "report": "x.ipynb", "status": "ok", "seat_v_max_m_s": 7.0},
            {"athlete": "Other", "report": "", "status": "failed"}]
    page = markdown.index_md(rows, [f"{name}.yaml: field 'name' = {name!r}: bad"], name, [])
    tokens = myst_tokens(page)
    kinds = [t.type for t in tokens]
    assert not {"html_inline", "html_block", "fence", "colon_fence", "math_inline",
                "myst_line_comment", "myst_block_break", "substitution_inline"} & set(kinds)
    assert [t.meta.get("name") for t in tokens if t.type == "myst_role"] == ["download"]  # the page's
    assert kinds.count("tr_open") == 3  # head + two rows: a '|' in the name opened no cell
    assert kinds.count("td_open") == 2 * 5
    links = [t for t in tokens if t.type == "link_open"]
    assert [t.attrs["href"] for t in links] == ["x.ipynb"]
    assert "<script" not in markdown.markdown_html(page)


@pytest.mark.parametrize("name", HOSTILE)
def test_report_title_is_one_plain_heading(name):
    tokens = myst_tokens(markdown.report_title(name))
    assert [t.type for t in tokens if t.type.endswith("_open")] == ["heading_open"]
    text = "".join(t.content for t in tokens if t.type == "text")
    assert text == "Athlete report: " + " ".join(name.split())


def test_grid_figure_escapes_its_title_so_no_script_can_close():
    import plotly.io as pio

    rows = [{"x": 1.0, "best_v_max_m_s": 7.0, "seat_v_max_m_s": 6.0}]
    fig = grid_figure(rows, ["x"], title="</script><script>alert(1)</script>")
    html = pio.to_html(fig, include_plotlyjs=False, full_html=False)
    assert html.count("<script") == 1 and "alert(1)</script>" not in html


# ---------------------------------------------------------------------------------------------
# The sweep's own arguments: one line, exit 2 (fast: nothing runs)
# ---------------------------------------------------------------------------------------------

@pytest.mark.slow
@pytest.mark.parametrize("case", ["file", "under-file", "proc", "dev-null"])
def test_bad_out_path_is_one_line_exit_2(tmp_path, case):
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    out = {"file": blocker, "under-file": blocker / "sub", "proc": Path("/proc/rcmodel-out"),
           "dev-null": Path("/dev/null")}[case]
    run = rcmodel("sweep", DEFAULT_ATHLETE, "--out", out, "--quick", cwd=tmp_path)
    assert run.returncode == 2, run.stderr
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rcmodel sweep: error: --out "), run.stderr
    assert "Traceback" not in run.stderr and run.stdout == ""


def test_check_out_dir_creates_a_missing_folder(tmp_path):
    assert sweep.check_out_dir(tmp_path / "a" / "b").is_dir()
    with pytest.raises(InputError):
        sweep.check_out_dir(Path("/proc/self/status"))


# ---------------------------------------------------------------------------------------------
# Isolation: any exception about one athlete is that athlete's failure (fast: reports faked)
# ---------------------------------------------------------------------------------------------

@pytest.fixture
def fake_reports(monkeypatch):
    """Reports without kernels: a real quick result of the paper's athlete; 'boom' files raise."""
    from rcmodel.studies.athlete import athlete_result

    base = athlete_result(*load_paper(), quick=True)

    def render(job, **kw):
        if "boom" in job.file:
            raise RecursionError("maximum recursion depth exceeded while thinking")
        result = {**base, "athlete": {**base["athlete"], "name": job.name}}
        return result, {f"{job.slug}.ipynb": "{}\n", f"{job.slug}.json": json.dumps(result) + "\n"}

    monkeypatch.setattr(sweep, "render_report", render)
    monkeypatch.setattr(sweep, "_check_template", lambda template: Path("unused.ipynb"))


def load_paper():
    from rcmodel.inputs.config import load

    return load(None, None)


def test_every_per_file_failure_is_one_line_and_a_failed_row(tmp_path, fake_reports, capsys):
    good = athlete_file(tmp_path, "good", "Good")
    boom = athlete_file(tmp_path, "boom", "Boom")
    folder = tmp_path / "a_folder.yaml"
    folder.mkdir()
    fifo = tmp_path / "fifo.yaml"
    os.mkfifo(fifo)
    text = tmp_path / "list.yaml"
    text.write_text("- just\n- a list\n")
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    files = [good, boom, folder, fifo, text, binary, tmp_path / "missing.yaml"]
    report = sweep.run([str(f) for f in files], tmp_path / "out", progress=False)
    err = [ln for ln in capsys.readouterr().err.splitlines() if ln.strip()]
    assert report.exit_status == 1
    assert [o.ok for o in report.outcomes] == [True] + [False] * 6
    assert len(err) == 6 and all(ln.startswith("rcmodel sweep: error: ") for ln in err), err
    for f in files[1:]:
        mine = [ln for ln in err if f"{Path(f).name}:" in ln]
        assert len(mine) == 1, (f, err)
    assert "RecursionError" in next(ln for ln in err if "boom.yaml" in ln)
    rows = (tmp_path / "out" / "summary.csv").read_text().splitlines()
    assert len(rows) == 1 + 7 and sum(",failed," in r for r in rows) == 6
    assert (tmp_path / "out" / "good.json").is_file()


# ---------------------------------------------------------------------------------------------
# Reruns: byte-identical, no machine paths (slow: real kernels)
# ---------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    """Two athletes (one with a hostile name), swept twice into the same folder, --jobs 2."""
    root = tmp_path_factory.mktemp("rerun")
    files = [athlete_file(root, "alice", "Alice"), athlete_file(root, "eve", EVE)]
    out = root / "out"
    first = rcmodel("sweep", *(f.name for f in files), "--out", out, "--jobs", 2, "--quick",
                    "--no-progress", cwd=root)
    before = snapshot(out)
    second = rcmodel("sweep", *(f.name for f in files), "--out", out, "--jobs", 2, "--quick",
                     "--no-progress", cwd=root)
    return {"root": root, "out": out, "runs": (first, second), "before": before,
            "after": snapshot(out), "files": files}


@pytest.mark.slow
def test_rerun_is_byte_identical_notebooks_included(two_runs):
    for run in two_runs["runs"]:
        assert run.returncode == 0, run.stderr
    assert two_runs["before"] == two_runs["after"]
    eve = names.slugify(EVE)
    assert sorted(two_runs["after"]) == ["alice.inputs.json", "alice.ipynb", "alice.json",
                                         f"{eve}.inputs.json", f"{eve}.ipynb", f"{eve}.json",
                                         "index.md", "summary.csv"]


@pytest.mark.slow
def test_no_output_holds_a_machine_path_or_a_time(two_runs):
    roots = {str(two_runs["root"]), str(Path.home()), sys.prefix, str(ROOT), "/tmp/"}
    for name, data in two_runs["after"].items():
        text = data.decode("utf-8")
        assert not [r for r in roots if r in text], name
    nb = nbformat.reads(two_runs["after"]["alice.ipynb"].decode(), as_version=4)
    assert set(nb.metadata["papermill"]) <= {"default_parameters", "parameters", "exception",
                                             "environment_variables", "input_path",
                                             "output_path", "version"}
    assert nb.metadata["papermill"]["parameters"]["athlete_file"] == "../alice.yaml"
    assert all("execution" not in c.metadata and "papermill" not in c.metadata for c in nb.cells)
    assert [c.id for c in nb.cells if "injected-parameters" in c.metadata.get("tags", [])] == \
        [notebook.INJECTED_ID]


@pytest.mark.slow
def test_hostile_name_is_escaped_in_the_title_and_the_outputs(two_runs):
    name = EVE
    nb = nbformat.reads(two_runs["after"][f"{names.slugify(EVE)}.ipynb"].decode(), as_version=4)
    first = next(c for c in nb.cells if c.cell_type == "markdown")
    assert first.source.splitlines()[0] == markdown.report_title(name)
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            html = out.get("data", {}).get("text/html", "")
            assert "<i>" not in html and "<code>{include}" not in html  # the name stays text
            assert "<code>a.csv" not in html
    index = two_runs["after"]["index.md"].decode()
    assert markdown.md_text(name) in index and "```{include}" not in index
    assert [t.meta.get("name") for t in myst_tokens(index) if t.type == "myst_role"] == ["download"]


@pytest.mark.slow
def test_report_carries_no_plotlyjs_and_its_export_inlines_it_once(two_runs, tmp_path):
    from rcmodel.report import export

    raw = two_runs["after"]["alice.ipynb"]
    nb = nbformat.reads(raw.decode(), as_version=4)
    outputs = [o for c in nb.cells for o in c.get("outputs", [])]
    html = [o.get("data", {}).get("text/html", "") for o in outputs]
    assert not [h for h in html if "plotly.js v" in h]  # the site loads plotly.js once, not each report
    assert len([h for h in html if "Plotly.newPlot" in h]) >= 4
    assert len(raw) < 1_500_000
    (tmp_path / "alice.ipynb").write_bytes(raw)
    page = export.export_html(tmp_path / "alice.ipynb").read_text(encoding="utf-8")
    assert page.count("* plotly.js v") == 1
    assert page.index("* plotly.js v") < page.index("Plotly.newPlot")
    assert 'src="https://' not in page


# ---------------------------------------------------------------------------------------------
# papermill users, an installed copy, a Dask cluster (slow)
# ---------------------------------------------------------------------------------------------

def test_template_parameters_are_typed_and_described():
    import papermill as pm

    params = pm.inspect_notebook(str(notebook.TEMPLATE))
    assert {k: v["inferred_type_name"] for k, v in params.items()} == {
        "athlete_file": "str", "params": "str", "quick": "bool", "result": "dict"}
    assert all(len(v["help"]) > 10 for v in params.values())


@pytest.mark.slow
def test_papermill_resolves_a_relative_athlete_path_against_the_callers_folder(tmp_path):
    (tmp_path / "squad").mkdir()
    athlete_file(tmp_path / "squad", "zoe", "Zoë")
    run = subprocess.run([sys.executable, "-m", "papermill", str(notebook.TEMPLATE), "out.ipynb",
                          "-p", "athlete_file", "squad/zoe.yaml", "-p", "quick", "True",
                          "--no-progress-bar"], cwd=tmp_path, capture_output=True, text=True,
                         timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    nb = nbformat.read(tmp_path / "out.ipynb", as_version=4)
    result = notebook.result_from_notebook(nb)
    assert result["athlete"] == {"name": "Zoë", "file": "zoe.yaml",
                                 "source": result["setup"]["source"]}


@pytest.mark.slow
def test_dask_cluster_gives_the_same_bytes_as_local_processes(two_runs, tmp_path):
    distributed = pytest.importorskip("distributed")
    root = two_runs["root"]
    out = root / "out-dask"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        run = rcmodel("sweep", *(f.name for f in two_runs["files"]), "--out", out,
                      "--scheduler", cluster.scheduler_address, "--quick", "--no-progress",
                      cwd=root)
    assert run.returncode == 0, run.stderr
    dask_files = snapshot(out)
    # the report names the athlete file relative to the output folder: "../alice.yaml" in both
    assert dask_files == two_runs["after"]
