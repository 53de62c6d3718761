"""The package's shape (ARCHITECTURE.md): layers imported downward only, small modules, thin pages.

Every module of ``src/rcmodel`` is parsed with ``ast`` (imports inside functions included, so an
import cycle cannot hide in a function body); the book's notebooks are parsed cell by cell.
"""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

import pytest

from rcmodel import paper

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "rcmodel"
BOOK = ROOT / "book"
MAX_LINES = 600

#: Layer of each top-level part of the package; a module may import its own layer and the layers
#: below it. The shared modules (rank 0) may be imported from anywhere and import no other layer.
LAYERS = {"errors": 0, "io": 0, "paper": 0, "chunks": 0, "nomenclature": 0,
          "inputs": 1, "model": 2, "studies": 3,
          "figures": 4, "report": 4, "apps": 5, "__main__": 5}   # __main__: python -m rcmodel (the CLI)
#: The interactive page belongs to the widgets (apps): it may hold the callbacks the app needs.
PAGES_WITH_CODE = {"interactive.ipynb"}


def _modules() -> dict[str, Path]:
    out = {}
    for path in SRC.rglob("*.py"):
        parts = list(path.relative_to(SRC.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _layer(module: str) -> int | None:
    """Rank of a module (``None`` for the package's own ``__init__``)."""
    parts = module.split(".")
    if len(parts) < 2:
        return None
    return LAYERS[parts[1]]


def _imports(module: str, path: Path) -> set[str]:
    """The rcmodel modules that ``module`` imports anywhere in its file (functions included)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("rcmodel"))
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")
                anchor = anchor[:len(anchor) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            if not base.startswith("rcmodel"):
                continue
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                found.add(sub if sub in MODULES else base)
    return {m for m in found if m in MODULES and m != module}


GRAPH = {m: _imports(m, p) for m, p in MODULES.items()}


def test_the_checker_sees_function_level_imports():
    """Guards the checker itself: an import inside a function body counts as an edge."""
    assert "rcmodel.studies.calibrate" in GRAPH["rcmodel.apps.cli"]   # imported in cmd_calibrate
    assert any(GRAPH.values())


@pytest.mark.parametrize("module", sorted(m for m in MODULES if _layer(m) is not None))
def test_imports_run_downward(module):
    """Guards the layer order inputs -> model -> studies -> figures/report -> apps."""
    rank = _layer(module)
    upward = sorted(m for m in GRAPH[module] if (_layer(m) or 0) > rank
                    or (rank == 0 and (_layer(m) or 0) > 0))
    assert not upward, f"{module} (layer {rank}) imports {upward} from a higher layer"


#: The model's families (ARCHITECTURE.md): ``body`` (shared physics) and the shared modules
#: ``search`` and ``race`` may be imported by every family; a family never imports another.
FAMILIES = ("paper", "push")
MODEL_SHARED = {"rcmodel.model.search", "rcmodel.model.race", "rcmodel.model.seat"}


def _family(module: str) -> str | None:
    parts = module.split(".")
    return parts[2] if len(parts) > 2 and parts[1] == "model" else None


def test_model_is_split_by_family():
    """Guards the tree: every model module lives in body/, a family's folder or the shared set."""
    loose = sorted(m for m in MODULES if _family(m) is not None and m.count(".") == 2
                   and m not in MODEL_SHARED and MODULES[m].name != "__init__.py")
    assert not loose, f"model modules outside body/, {'/, '.join(FAMILIES)}/: {loose}"
    assert {_family(m) for m in MODULES if _family(m)} >= {"body", *FAMILIES}


@pytest.mark.parametrize("module", sorted(m for m in MODULES if _family(m) is not None))
def test_families_do_not_import_each_other(module):
    """Guards the family boundaries: paper <-/-> push; body and the shared modules import no family."""
    mine = _family(module)
    bad = sorted(n for n in GRAPH[module] if _family(n) in FAMILIES and _family(n) != mine)
    assert not bad, f"{module} imports {bad} from another model family"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_private_name_crosses_a_module(module):
    """Guards 'no private names across modules': no ``from X import _y`` nor ``x._y`` of an
    rcmodel module imported here."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    aliases, bad = {}, []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("rcmodel"):
            bad += [f"from {node.module} import {a.name}" for a in node.names
                    if a.name.startswith("_") and a.name != "__version__"]
            aliases.update({a.asname or a.name: f"{node.module}.{a.name}" for a in node.names})
        elif isinstance(node, ast.Import):
            aliases.update({a.asname or a.name: a.name for a in node.names
                            if a.name.startswith("rcmodel")})
    for node in ast.walk(tree):
        if (isinstance(node, ast.Attribute) and node.attr.startswith("_")
                and not node.attr.startswith("__") and isinstance(node.value, ast.Name)
                and aliases.get(node.value.id, "") in MODULES):
            bad.append(f"{node.value.id}.{node.attr} (line {node.lineno})")
    assert not bad, f"{module} reaches private names of other modules: {bad}"


def test_no_import_cycle():
    """Guards against cycles between modules, module-level or hidden inside functions."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for n in sorted(GRAPH[m]):
            if state.get(n) == 1:
                raise AssertionError("import cycle: " + " -> ".join(stack[stack.index(n):] + [n]))
            if n not in state:
                visit(n)
        stack.pop()
        state[m] = 2

    for m in sorted(GRAPH):
        if m not in state:
            visit(m)


def _fallback(handler) -> bool:
    """An ``except ImportError:`` block: what it binds is the optional import's stand-in."""
    names = handler.type.elts if isinstance(handler.type, ast.Tuple) else [handler.type]
    return any(isinstance(n, ast.Name) and n.id in ("ImportError", "ModuleNotFoundError")
               for n in names)


def _module_level(body):
    """Statements run at import time: the body and what if/try/with blocks at that level hold
    (not an ``except ImportError:`` block's stand-in for an optional import)."""
    for node in body:
        yield node
        for field in ("body", "orelse", "finalbody"):
            if isinstance(node, (ast.If, ast.Try, ast.With)):
                yield from _module_level(getattr(node, field, []))
        for handler in getattr(node, "handlers", []):
            if not _fallback(handler):
                yield from _module_level(handler.body)


def _shadowed_imports(source: str) -> list[str]:
    """Module-level names bound by an import and bound again by a def, class or assignment.

    ruff's F811 reports a redefinition only while the first binding is *unused*; an import used
    at import time and later shadowed by ``def`` (``studies/combined.py``'s module ``search`` and
    its function ``search()``: every call inside a function then reaches the function) passes
    ``ruff check --select ALL``. This check catches it.
    """
    imported, bound = {}, []
    for node in _module_level(ast.parse(source).body):
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            imported.update({(a.asname or a.name).split(".")[0]: node.lineno for a in node.names})
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            bound.append((node.name, node.lineno))
        elif isinstance(node, (ast.Assign, ast.AnnAssign, ast.AugAssign, ast.For)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            bound += [(n.id, node.lineno) for t in targets for n in ast.walk(t)
                      if isinstance(n, ast.Name)]
    return [f"{name}: imported on line {imported[name]}, bound again on line {line}"
            for name, line in bound if name in imported]


def test_shadow_check_catches_a_module_shadowed_by_a_function():
    """Guards the check itself, on the pattern that broke ``rcmodel calibrate --search``."""
    bug = ("from rcmodel.model import search\n"
           "QUICK = search.QUICK_GRIDS\n"
           "def screen():\n    return search.QUICK_GRIDS\n"
           "def search():\n    return screen()\n")
    assert _shadowed_imports(bug) == ["search: imported on line 1, bound again on line 5"]
    assert _shadowed_imports("import numpy as np\nnp = None\n")
    assert _shadowed_imports("try:\n    import yaml\nexcept OSError:\n    yaml = None\n")
    # an optional import's stand-in is not a shadow
    assert not _shadowed_imports("try:\n    import fcntl\nexcept ImportError:\n    fcntl = None\n")
    fixed = bug.replace("import search", "import search as model_search")
    assert not _shadowed_imports(fixed.replace("search.Q", "model_search.Q"))


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_import_is_shadowed(module):
    """Guards against a module-level name that is both an import and a def/class/assignment."""
    found = _shadowed_imports(MODULES[module].read_text(encoding="utf-8"))
    assert not found, f"{MODULES[module].relative_to(ROOT)}: " + "; ".join(found)


@pytest.mark.parametrize("module", sorted(MODULES))
def test_module_is_at_most_600_lines(module):
    """Guards the module size limit of the house style (split by concern when it grows)."""
    n = len(MODULES[module].read_text(encoding="utf-8").splitlines())
    assert n <= MAX_LINES, f"{MODULES[module].relative_to(ROOT)} has {n} lines (limit {MAX_LINES})"


def _paper_result_values() -> set[float]:
    """The paper's distinctive result numbers (sec. 3 and 4), in mm and in m for the heights."""
    vals = {paper.LONG_COARSE_V_MAX_M_S, paper.LONG_FINE_V_MAX_M_S, paper.SPRINT_START_T_100M_S,
            paper.SPRINT_START_V_MAX_M_S, paper.SPRINT_OPT_T_100M_S, paper.SPRINT_OPT_V_MAX_M_S,
            *paper.SAURET_V_MAX_M_S, paper.SAURET_BEST_T_100M_S}
    for y_mm in (paper.LONG_FINE_SHOULDER_MM[1], paper.SPRINT_OPT_PELVIS_MM[1]):
        vals |= {y_mm, y_mm / 1000}
    return vals


@pytest.mark.parametrize("module", sorted(m for m in MODULES if m != "rcmodel.paper"))
def test_paper_numbers_are_typed_only_in_paper_py(module):
    """Guards one home per fact: code outside rcmodel.paper imports the paper's numbers."""
    values = _paper_result_values()
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    typed = sorted({(n.lineno, n.value) for n in ast.walk(tree) if isinstance(n, ast.Constant)
                    and type(n.value) in (int, float) and float(n.value) in values})
    assert not typed, f"{module}: paper numbers typed at (line, value) {typed}"


# --------------------------------------------------------------------------------------------
# Notebooks: thin pages, no paper number typed in
# --------------------------------------------------------------------------------------------

def _paper_patterns():
    """Text forms of the paper's result numbers (sec. 3 and 4), from :mod:`rcmodel.paper`.

    The decimals (8.88, 21.21, ...) and the positions as printed ("(80, 332)") are distinctive;
    small round numbers (20, 100) are not checked, they occur everywhere for other reasons.
    """
    values = [paper.LONG_COARSE_V_MAX_M_S, paper.LONG_FINE_V_MAX_M_S, paper.SPRINT_START_T_100M_S,
              paper.SPRINT_START_V_MAX_M_S, paper.SPRINT_OPT_T_100M_S, paper.SPRINT_OPT_V_MAX_M_S,
              *paper.SAURET_V_MAX_M_S, paper.SAURET_BEST_T_100M_S]
    pats = [rf"(?<![\d.]){re.escape(f'{v:g}')}(?![\d])" for v in values]
    for pos in (paper.LONG_COARSE_SHOULDER_MM, paper.LONG_FINE_SHOULDER_MM,
                paper.SPRINT_START_PELVIS_MM, paper.SPRINT_OPT_PELVIS_MM):
        pats.append(rf"\(\s*{pos[0]:g}(\.0)?\s*,\s*{pos[1]:g}(\.0)?\s*\)")
    for y_mm in (paper.LONG_FINE_SHOULDER_MM[1], paper.SPRINT_OPT_PELVIS_MM[1]):
        pats.append(rf"(?<![\d.])0?\.{y_mm:03.0f}(?!\d)")          # the same height in metres
    lo, hi = paper.CONTACT_DEG
    pats.append(rf"(?<!\d){lo:g}\s*(–|-|to)\s*{hi:g}(?!\d)")
    return re.compile("|".join(f"(?:{p})" for p in pats))


PAPER_TEXT = _paper_patterns()
NOTEBOOKS = sorted(BOOK.glob("*.ipynb"))


def _cells(path):
    return json.loads(path.read_text(encoding="utf-8"))["cells"]


def _python(source: str) -> str:
    return "\n".join("" if line.lstrip().startswith(("%", "!")) else line
                     for line in source.splitlines())


def test_paper_pattern_catches_a_typed_number():
    """Guards the notebook check itself: typed paper numbers are found, glued ones are not."""
    assert PAPER_TEXT.search("V_PAPER = 8.88")
    assert PAPER_TEXT.search("the paper's optimum (80, 332) mm")
    assert PAPER_TEXT.search("shoulder(0.080, 0.332)")
    assert PAPER_TEXT.search("contact 70–260°")
    assert not PAPER_TEXT.search("{glue:text}`paper_long_fine_v_max_m_s` m/s at 18.88 s")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_has_no_def_or_class(path):
    """Guards thin pages: logic lives in rcmodel.studies / rcmodel.figures, not in a page."""
    if path.name in PAGES_WITH_CODE:
        pytest.skip("the interactive page is the widgets' (apps layer)")
    bad = []
    for i, cell in enumerate(_cells(path)):
        if cell["cell_type"] != "code":
            continue
        tree = ast.parse(_python("".join(cell["source"])))
        bad += [f"cell {i}: {type(n).__name__} {n.name}" for n in ast.walk(tree)
                if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef))]
    assert not bad, f"{path.name}: " + "; ".join(bad)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_types_no_paper_number(path):
    """Guards one home per fact: a page glues rcmodel.paper's numbers instead of typing them."""
    bad = []
    for i, cell in enumerate(_cells(path)):
        for line in "".join(cell["source"]).splitlines():
            m = PAPER_TEXT.search(line)
            if m:
                bad.append(f"cell {i}: {m.group(0)!r} in {line.strip()[:80]!r}")
    assert not bad, f"{path.name}: " + "; ".join(bad)


#: The pages whose code is only calls: one study, one loop that glues its texts, its figures and
#: tables. The reproduction and sensitivity pages still glue texts from several studies, in more
#: than one loop, and the seat page reads the athletes folder itself; the interactive page belongs
#: to the widgets.
THIN_PAGES = ("beyond.ipynb", "energy.ipynb", "energy_map.ipynb", "methods.ipynb", "sprint.ipynb",
              "validation.ipynb", "workspace.ipynb")
#: What a thin page imports: the studies, the figures and the paper's numbers; no model, no
#: inputs, no numpy or math to derive a number with.
THIN_IMPORTS = ("rcmodel.studies", "rcmodel.figures", "rcmodel.paper")
#: Builtins that derive a number.
DERIVING = {"round", "min", "max", "sum", "abs", "int", "float", "len", "sorted"}


def _is_glue(node) -> bool:
    return isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "glue"


def _thin_page_problems(sources: list[str]) -> list[str]:
    """Why a page's code cells are not thin (empty if they are).

    Every ``glue()`` is the one statement of the page's one loop over a study's texts
    (``for key, text in ....items():``); no cell does arithmetic, formats a number (an f-string
    format spec), calls a deriving builtin or imports anything but :data:`THIN_IMPORTS`.
    """
    bad, loops, glues = [], 0, 0
    for i, source in enumerate(sources):
        tree = ast.parse(_python(source))
        in_loop = set()
        for node in ast.walk(tree):
            if (isinstance(node, ast.For) and isinstance(node.iter, ast.Call)
                    and isinstance(node.iter.func, ast.Attribute) and node.iter.func.attr == "items"
                    and len(node.body) == 1 and isinstance(node.body[0], ast.Expr)
                    and _is_glue(node.body[0].value)):
                loops += 1
                in_loop.add(id(node.body[0].value))
        for node in ast.walk(tree):
            if _is_glue(node):
                glues += 1
                if id(node) not in in_loop:
                    bad.append(f"cell {i}: glue() outside the page's loop: {ast.unparse(node)[:60]}")
            elif isinstance(node, (ast.BinOp, ast.AugAssign)):
                bad.append(f"cell {i}: arithmetic {ast.unparse(node)[:60]}")
            elif isinstance(node, ast.FormattedValue) and node.format_spec is not None:
                bad.append(f"cell {i}: a number formatted in the page: {ast.unparse(node)[:60]}")
            elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                  and node.func.id in DERIVING):
                bad.append(f"cell {i}: {node.func.id}() derives a number in the page")
            elif isinstance(node, (ast.Import, ast.ImportFrom)):
                base = node.module if isinstance(node, ast.ImportFrom) else ""
                names = [f"{base}.{a.name}" if base else a.name for a in node.names]
                bad += [f"cell {i}: imports {n}" for n in names
                        if not n.startswith(tuple(m + suffix for m in THIN_IMPORTS for suffix in ".="))
                        and n not in THIN_IMPORTS]
    if (loops, glues) != (1, 1):
        bad.append(f"{glues} glue() calls in {loops} glue loops (one loop over a study's texts)")
    return bad


def test_thin_page_check_catches_inline_derivations():
    """Guards the check itself, on the patterns the older pages held (issue 22)."""
    head = ("from rcmodel import paper\nfrom rcmodel.studies import energy\n"
            "from rcmodel.figures import glue\ntexts = {**paper.text(), **energy.texts(energy.study())}\n"
            "for key, text in texts.items():\n    glue(key, text, display=False)")
    assert _thin_page_problems([head, "figures.energy_vs_alpha(study.at_vmax)"]) == []
    hand = 'glue("hand_speed", f"{v * chair.rim_radius_m / chair.wheel_radius_m:.2f}", display=False)'
    found = _thin_page_problems([head, hand])
    assert any("outside the page's loop" in p for p in found)
    assert any("arithmetic" in p for p in found) and any("formatted" in p for p in found)
    assert any("2 glue() calls" in p for p in found)
    ceil = "import math\nn = math.ceil(L / cycle_m)"
    assert {"cell 1: imports math", "cell 1: arithmetic L / cycle_m"} <= set(
        _thin_page_problems([head, ceil]))
    model = "from rcmodel.model.paper import longdist\nv = round(longdist.max_speed(s, p, x, y).v_max_m_s, 2)"
    assert {"cell 1: imports rcmodel.model.paper.longdist", "cell 1: round() derives a number in the page"} \
        <= set(_thin_page_problems([head, model]))
    two_loops = head + "\nfor key, text in shoulder.texts(s).items():\n    glue(key, text, display=False)"
    assert _thin_page_problems([two_loops]) == [
        "2 glue() calls in 2 glue loops (one loop over a study's texts)"]


@pytest.mark.parametrize("name", THIN_PAGES)
def test_page_is_thin(name):
    """Guards thin pages: a study computes and words every number once; the page shows it."""
    sources = ["".join(c["source"]) for c in _cells(BOOK / name) if c["cell_type"] == "code"]
    problems = _thin_page_problems(sources)
    assert not problems, f"{name}: " + "; ".join(problems)
