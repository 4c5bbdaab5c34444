"""The import layering of lvmdo (issue 19 item 1, docs/architecture.md).

Over the AST import graph of ``lvmdo/`` (top-level *and* function-local imports):
(a) no import cycle, (b) every import goes to the same or a lower layer of :data:`LAYERS`,
(c) at most :data:`MAX_DEFERRED` function-local ``lvmdo`` imports, each with a ``# deferred:``
reason, (d) ``lvmdo check`` and ``lvmdo staging`` do not import OpenMDAO's model code or Dymos.
The checker is tested on small synthetic graphs too, so that it is known to fail.
"""
from __future__ import annotations

import ast
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

#: the repository (found by its pyproject.toml, so the test may move into a subfolder of tests/)
ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())
PACKAGE = ROOT / "lvmdo"

#: (layer, name, module prefixes), lowest first. A module belongs to the layer of its longest
#: matching prefix (``lvmdo.study.schema`` is in "study schema", ``lvmdo.study.loader`` in "study").
#: An import may go to the same layer or a lower one; docs/architecture.md gives the reasons.
LAYERS = (
    (0, "base", ("lvmdo", "lvmdo._lazy", "lvmdo._version", "lvmdo.constants", "lvmdo.units", "lvmdo.errors", "lvmdo.numerics",
                 "lvmdo.kinds", "lvmdo.catalog", "lvmdo.result", "lvmdo.writers")),
    (1, "physics", ("lvmdo.earth", "lvmdo.atmosphere", "lvmdo.aero", "lvmdo.propulsion", "lvmdo.mass",
                    "lvmdo.orbits", "lvmdo.staging", "lvmdo.geometry")),
    (2, "drivers", ("lvmdo.drivers", "lvmdo.upstream")),
    (3, "study schema", ("lvmdo.study.fields", "lvmdo.study.errors", "lvmdo.study.design_spec",
                         "lvmdo.study.sensitivity_spec", "lvmdo.study.motor_spec", "lvmdo.study.architecture_spec",
                         "lvmdo.study.dispersion_spec",
                         "lvmdo.study.schema", "lvmdo.study.toml_text")),
    (4, "ode and vehicle", ("lvmdo.ode", "lvmdo.vehicle")),
    (5, "study", ("lvmdo.study",)),
    (6, "builders", ("lvmdo.trajectory", "lvmdo.design")),
    (7, "post", ("lvmdo.post",)),
    (8, "approaches", ("lvmdo.approaches", "lvmdo.doe")),
    (9, "pipeline and reports", ("lvmdo.pipeline", "lvmdo.reports")),
    (10, "entry points", ("lvmdo.api", "lvmdo.cli", "lvmdo.__main__")),
)

#: function-local lvmdo imports allowed in all (issue 19: "at most ~20, each with a reason")
MAX_DEFERRED = 20


# ----------------------------------------------------------------------------- the graph
def module_files(root: Path = ROOT) -> dict[str, Path]:
    out = {}
    for path in sorted((root / "lvmdo").rglob("*.py")):
        parts = list(path.relative_to(root).with_suffix("").parts)
        if "catalog" in parts[1:-1]:  # data-only packages mapped into lvmdo.catalog by setup.py
            continue
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _targets(module: str, is_package: bool, node, modules) -> list[str]:
    """The lvmdo modules an import statement loads (``from a.b import c``: ``a.b.c`` if a module)."""
    if isinstance(node, ast.Import):
        names = [a.name for a in node.names]
    else:
        base = node.module or ""
        if node.level:
            pkg = module.split(".") if is_package else module.split(".")[:-1]
            pkg = pkg[:len(pkg) - (node.level - 1)]
            base = ".".join(pkg + ([node.module] if node.module else []))
        names = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names]
    top, out = module.split(".")[0], []  # lvmdo (or a synthetic package in the tests below)
    for name in names:
        if name != top and not name.startswith(top + "."):
            continue
        while name not in modules and "." in name:
            name = name.rsplit(".", 1)[0]
        if name != module and name not in out:
            out.append(name)
    return out


def parse_imports(module: str, source: str, is_package: bool, modules) -> list[dict]:
    """Every lvmdo import of ``source``: target, line, inside a function or not, its comment."""
    tree = ast.parse(source)
    lines = source.splitlines()
    found = []

    def visit(node, in_function):
        for child in ast.iter_child_nodes(node):
            inside = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                own = " ".join(lines[child.lineno - 1:child.end_lineno])
                above = lines[child.lineno - 2] if child.lineno >= 2 else ""
                reason = "# deferred:" in own or above.strip().startswith("# deferred:")
                for target in _targets(module, is_package, child, modules):
                    found.append({"target": target, "line": child.lineno, "local": in_function, "reason": reason})
            visit(child, inside)

    visit(tree, False)
    return found


def add_package_imports(graph: dict[str, list[dict]]) -> dict[str, list[dict]]:
    """Importing ``a.b.c`` first runs the ``__init__`` of ``a`` and ``a.b``: what such a package
    imports at its top, the importer depends on too (implicit edges to those modules, ``"via"``
    the package). A module's own packages are running already, not an edge."""
    eager = {m: [i["target"] for i in imps if not i["local"]] for m, imps in graph.items()}
    for module, imports in graph.items():
        own = {module.rsplit(".", k)[0] for k in range(1, module.count(".") + 1)}
        seen = {i["target"] for i in imports}
        for imp in list(imports):
            parts = imp["target"].split(".")
            for k in range(1, len(parts)):
                package = ".".join(parts[:k])
                if package in own or package == module or not eager.get(package) or package in seen:
                    continue
                # the package's __init__ runs first: an edge to it (a loop through it is a cycle,
                # even back to this module) that the layer check reads through to what it imports
                seen.add(package)
                imports.append(dict(imp, target=package, via=imp["target"], implicit=True))
                for target in eager[package]:
                    if target not in seen and target != module and target not in own:
                        seen.add(target)
                        imports.append(dict(imp, target=target, via=package))
    return graph


def import_graph(root: Path = ROOT) -> dict[str, list[dict]]:
    files = module_files(root)
    return add_package_imports({m: parse_imports(m, p.read_text(encoding="utf-8"), p.name == "__init__.py", files)
                                for m, p in files.items()})


# ----------------------------------------------------------------------------- the checks
def layer_of(module: str, layers=LAYERS) -> tuple[int, str] | None:
    best = None
    for number, name, prefixes in layers:
        for p in prefixes:
            if (module == p or (p != "lvmdo" and module.startswith(p + "."))) and (best is None or len(p) > best[0]):
                best = (len(p), number, name)
    return None if best is None else best[1:]


def layer_violations(graph, layers=LAYERS) -> list[str]:
    out = []
    for module, imports in sorted(graph.items()):
        mine = layer_of(module, layers)
        if mine is None:
            out.append(f"{module}: in no layer of LAYERS")
            continue
        for imp in imports:
            if imp.get("implicit"):
                continue
            theirs = layer_of(imp["target"], layers)
            if theirs is not None and theirs[0] > mine[0]:
                via = f" (run by its package {imp['via']})" if "via" in imp else ""
                out.append(f"{module}:{imp['line']} imports {imp['target']}{via} (layer {theirs[0]} {theirs[1]}) "
                           f"from layer {mine[0]} {mine[1]}")
    return out


def cycles(graph) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan), each sorted."""
    edges = {m: sorted({i["target"] for i in imps if i["target"] in graph}) for m, imps in graph.items()}
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def connect(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 10000))
    try:
        for v in sorted(edges):
            if v not in index:
                connect(v)
    finally:
        sys.setrecursionlimit(limit)
    return out


def deferred_imports(graph) -> list[tuple[str, str, int, bool]]:
    """(module, target, line, has a '# deferred:' reason) of every function-local lvmdo import."""
    return [(m, i["target"], i["line"], i["reason"]) for m, imps in sorted(graph.items()) for i in imps if i["local"]]


# ----------------------------------------------------------------------------- lvmdo itself
@pytest.fixture(scope="module")
def graph():
    return import_graph()


def test_no_import_cycle(graph):
    assert cycles(graph) == [], "import cycles (counting function-local imports)"


def test_imports_go_down_the_layers(graph):
    assert layer_violations(graph) == []


def test_few_deferred_imports_each_with_a_reason(graph):
    local = deferred_imports(graph)
    assert len(local) <= MAX_DEFERRED, "\n".join(f"{m}:{n} -> {t}" for m, t, n, _ in local)
    missing = [f"{m}:{n} imports {t} inside a function without a '# deferred: <reason>' comment"
               for m, t, n, reason in local if not reason]
    assert missing == []


def test_every_module_has_a_layer(graph):
    assert [m for m in graph if layer_of(m) is None] == []


#: run in a fresh interpreter: the two CLI fast paths, then what they imported
_FAST_PATHS = r"""
import json, sys
from lvmdo.cli import main
out = {}
out["check"] = main(["check", "studies/vega_peo.toml"])
out["staging"] = main(["staging", "studies/table3_2_2stage_150kg.toml", "--quiet", "--out", sys.argv[1]])
out["modules"] = sorted(sys.modules)
print("RESULT " + json.dumps(out))
"""


def test_check_and_staging_do_not_import_openmdao_models_or_dymos(tmp_path):
    """``lvmdo check`` (a trajectory study with driver settings: vega_peo) and ``lvmdo staging``
    stay free of openmdao.api and Dymos. openmdao.utils (warning filters, unit conversion) is light
    and imported by lvmdo.cli and lvmdo.units on purpose."""
    env = dict(os.environ, OPENMDAO_USE_MPI="0", PYTHONPATH=str(ROOT))
    p = subprocess.run([sys.executable, "-c", _FAST_PATHS, str(tmp_path)], cwd=ROOT, env=env,
                       capture_output=True, text=True, timeout=300)
    line = next((s for s in p.stdout.splitlines() if s.startswith("RESULT ")), None)
    assert line is not None, p.stdout + p.stderr
    out = json.loads(line[len("RESULT "):])
    assert out["check"] == 0 and out["staging"] == 0, p.stderr
    heavy = [m for m in out["modules"] if m in ("openmdao.api", "openmdao.core.problem", "openmdao.core.component")
             or m == "dymos" or m.startswith("dymos.")]
    assert heavy == []


# ----------------------------------------------------------------------------- the checker can fail
SYNTHETIC_LAYERS = ((0, "low", ("pkg.low",)), (1, "high", ("pkg.high",)))


def _synthetic(sources: dict[str, str]) -> dict[str, list[dict]]:
    mods = set(sources)
    return {m: parse_imports(m, src, False, mods) for m, src in sources.items()}


def test_checker_finds_a_planted_upward_import():
    g = _synthetic({"pkg.low.a": "from pkg.high.b import f\n", "pkg.high.b": "def f():\n    pass\n"})
    assert layer_violations(g, SYNTHETIC_LAYERS) == ["pkg.low.a:1 imports pkg.high.b (layer 1 high) from layer 0 low"]


def test_checker_passes_a_downward_import():
    g = _synthetic({"pkg.low.a": "X = 1\n", "pkg.high.b": "from pkg.low.a import X\n"})
    assert layer_violations(g, SYNTHETIC_LAYERS) == [] and cycles(g) == []


def test_checker_finds_a_cycle_through_a_function_local_import():
    g = _synthetic({"pkg.low.a": "from pkg.low.b import g\n",
                    "pkg.low.b": "def g():\n    from pkg.low.a import X\n    return X\n"})
    assert cycles(g) == [["pkg.low.a", "pkg.low.b"]]
    # the local import is seen as deferred, without a reason
    assert deferred_imports(g) == [("pkg.low.b", "pkg.low.a", 2, False)]


def test_checker_reads_a_deferred_reason_on_the_line_or_above():
    g = _synthetic({"pkg.low.a": "def f():\n    # deferred: heavy\n    from pkg.low.b import g\n"
                                 "    from pkg.low.b import h  # deferred: heavy too\n    from pkg.low.b import k\n",
                    "pkg.low.b": "def g():\n    pass\n"})
    assert [r for *_, r in deferred_imports(g)] == [True, True, False]


def test_checker_sees_the_package_init_an_import_runs():
    """The loop this found in lvmdo itself: vehicle.design imported study.schema, which ran
    lvmdo/study/__init__.py, which imported the loader -> checks -> vehicle.design."""
    mods = {"pkg.low", "pkg.low.schema", "pkg.low.other", "pkg.high.b"}
    g = add_package_imports({m: parse_imports(m, src, m == "pkg.low", mods) for m, src in {
        "pkg.low": "from pkg.high.b import f\n", "pkg.low.schema": "X = 1\n", "pkg.low.other": "from pkg.low.schema import X\n",
        "pkg.high.b": "from pkg.low.schema import X\ndef f():\n    pass\n"}.items()})
    assert cycles(g) == [["pkg.high.b", "pkg.low"]]  # pkg.low.other is inside pkg.low: no edge to it
    assert layer_violations(g, ((0, "low", ("pkg.low",)), (1, "high", ("pkg.high",)))) == [
        "pkg.low:1 imports pkg.high.b (layer 1 high) from layer 0 low"]


def test_lvmdo_layers_reject_an_import_from_the_catalog_up_to_the_loader():
    """The loop issue 19 names first (catalog -> study.loader), planted into lvmdo's own table."""
    g = {"lvmdo.catalog": [{"target": "lvmdo.study.loader", "line": 1, "local": True, "reason": False}],
         "lvmdo.study.loader": [{"target": "lvmdo.catalog", "line": 1, "local": False, "reason": False}]}
    assert layer_violations(g) == ["lvmdo.catalog:1 imports lvmdo.study.loader (layer 5 study) from layer 0 base"]
    assert cycles(g) == [["lvmdo.catalog", "lvmdo.study.loader"]]
