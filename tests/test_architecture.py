"""The layout's contracts (docs/architecture.md), each held by a test.

* the core imports neither Pinocchio nor matplotlib;
* no module imports a ``_private`` name of another module;
* no import cycle among the package's modules, counting function-local imports (imports
  under ``if TYPE_CHECKING:`` are for type checkers only and are not counted);
* the MotionPlan protocol: a PTPPlan satisfies it, its ``sample`` gives ``Samples``, and
  check / plot / viz / export refuse anything else with a typed error;
* each S-curve formula is written once (the duration ``8 Ts + 4 Tj + 2 Ta + Tv``).
"""

from __future__ import annotations

import ast
import functools
import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import scurve_ptp
from scurve_ptp import InvalidInputError, MotionPlan, Samples, load_robot, plan_ptp

SRC = pathlib.Path(scurve_ptp.__file__).resolve().parent
PACKAGE = "scurve_ptp"


@functools.cache
def _modules() -> dict[str, pathlib.Path]:
    out = {}
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).with_suffix("")
        parts = [PACKAGE, *rel.parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _is_package(name: str, modules: dict[str, pathlib.Path]) -> bool:
    return modules[name].name == "__init__.py"


def _resolve(module: str, node: ast.ImportFrom, modules: dict[str, pathlib.Path]) -> str:
    if node.level == 0:
        return node.module or ""
    base = module.split(".")
    if not _is_package(module, modules):
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join([*base, *([node.module] if node.module else [])])


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    """ids of the import nodes under ``if TYPE_CHECKING:``."""
    skip: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            for sub in node.body:
                for inner in ast.walk(sub):
                    skip.add(id(inner))
    return skip


@functools.cache
def _trees() -> dict[str, ast.Module]:
    """Every module's syntax tree, parsed once for the whole file."""
    return {name: ast.parse(path.read_text(encoding="utf-8"))
            for name, path in _modules().items()}


@functools.cache
def _texts() -> dict[str, str]:
    return {name: path.read_text(encoding="utf-8") for name, path in _modules().items()}


@functools.cache
def _imports() -> dict[str, list[tuple[str, str | None]]]:
    """Per module, the (imported module, imported name or None) pairs of the package."""
    modules = _modules()
    out: dict[str, list[tuple[str, str | None]]] = {}
    for name, tree in _trees().items():
        skip = _type_checking_nodes(tree)
        found: list[tuple[str, str | None]] = []
        for node in ast.walk(tree):
            if id(node) in skip:
                continue
            if isinstance(node, ast.ImportFrom):
                target = _resolve(name, node, modules)
                if not target.startswith(PACKAGE):
                    continue
                for alias in node.names:
                    sub = f"{target}.{alias.name}"
                    found.append((sub, None) if sub in modules else (target, alias.name))
            elif isinstance(node, ast.Import):
                found += [(a.name, None) for a in node.names if a.name.startswith(PACKAGE)]
        out[name] = found
    return out


#: Run in ONE fresh interpreter: the core is imported with Pinocchio and matplotlib blocked,
#: then every module is imported first (all ``scurve_ptp`` modules dropped from
#: ``sys.modules`` before each), and the outcome is written as JSON to ``argv[1]``.
_IMPORT_PROBE = """
import importlib, json, sys, traceback
out = {"core": None, "core_error": None, "modules": {}}
sys.modules["pinocchio"] = None
sys.modules["matplotlib"] = None
try:
    import scurve_ptp.core as c
    import scurve_ptp
    out["core"] = c.plan_axis(0, 1, 1, 2, 3, 4).duration
except BaseException:
    out["core_error"] = traceback.format_exc()
del sys.modules["pinocchio"], sys.modules["matplotlib"]
for name in json.loads(sys.argv[2]):
    for mod in [m for m in sys.modules if m == "scurve_ptp" or m.startswith("scurve_ptp.")]:
        del sys.modules[mod]
    try:
        importlib.import_module(name)
        out["modules"][name] = None
    except BaseException:
        out["modules"][name] = traceback.format_exc()[-2000:]
with open(sys.argv[1], "w", encoding="utf-8") as fh:
    json.dump(out, fh)
"""

_FIRST_IMPORTS = sorted(m for m in _modules() if not m.endswith("__main__"))


@pytest.fixture(scope="module")
def import_report(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """What the one probe interpreter saw (see ``_IMPORT_PROBE``)."""
    out = tmp_path_factory.mktemp("imports") / "report.json"
    res = subprocess.run([sys.executable, "-c", _IMPORT_PROBE, str(out),
                          json.dumps(_FIRST_IMPORTS)],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    return json.loads(out.read_text(encoding="utf-8"))


def test_core_imports_without_pinocchio_or_matplotlib(import_report):
    assert import_report["core_error"] is None, import_report["core_error"]
    assert import_report["core"] > 0


def test_import_probe_sees_a_failing_first_import(tmp_path):
    """The probe is able to fail: a module that raises on import is reported, not hidden."""
    bad = tmp_path / "boom_mod.py"
    bad.write_text("raise ImportError('boom')\n", encoding="utf-8")
    out = tmp_path / "r.json"
    code = f"import sys; sys.path.insert(0, {str(tmp_path)!r}); exec({_IMPORT_PROBE!r})"
    res = subprocess.run([sys.executable, "-c", code, str(out), json.dumps(["boom_mod"])],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    assert "boom" in json.loads(out.read_text(encoding="utf-8"))["modules"]["boom_mod"]


def test_no_private_name_crosses_a_module():
    bad = []
    for name, pairs in _imports().items():
        for target, imported in pairs:
            if imported is not None and imported.startswith("_") \
                    and not imported.startswith("__") and target != name:
                bad.append(f"{name} imports {target}.{imported}")
            if imported is None and target.rsplit(".", 1)[-1].startswith("_") \
                    and target not in (f"{PACKAGE}._validate",):
                bad.append(f"{name} imports the private module {target}")
    assert not bad, bad
    # attribute access to another module's private name: `mod._name`
    for name, tree in _trees().items():
        aliases = {a.asname or a.name for n in ast.walk(tree)
                   if isinstance(n, ast.ImportFrom | ast.Import) for a in n.names}
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and node.attr.startswith("_") \
                    and not node.attr.startswith("__") and isinstance(node.value, ast.Name) \
                    and node.value.id in aliases:
                bad.append(f"{name}: {node.value.id}.{node.attr}")
    assert not bad, bad


def _owner(target: str, modules: dict[str, pathlib.Path]) -> str:
    while target not in modules:
        target = target.rsplit(".", 1)[0]
    return target


def test_no_import_cycle():
    modules = _modules()
    graph = {
        name: {_owner(t, modules) for t, _ in pairs} - {name}
        for name, pairs in _imports().items()
    }
    # Importing a.b.c first runs the __init__ of a.b (unless it is the importer's own
    # ancestor, already running): an edge to every such package.
    for name in list(graph):
        for target in list(graph[name]):
            parts = target.split(".")
            for k in range(2, len(parts)):
                pkg = ".".join(parts[:k])
                if pkg in modules and not name.startswith(pkg + ".") and pkg != name:
                    graph[name].add(pkg)
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                cycle = stack[stack.index(nxt):] + [nxt]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node)


@pytest.mark.parametrize("module", _FIRST_IMPORTS)
def test_every_module_imports_first(module, import_report):
    """Each module imported alone, first (every ``scurve_ptp`` module dropped from
    ``sys.modules`` before it; a cycle through a package __init__ shows up as an ImportError
    here). One interpreter runs them all (was one per module: 49 interpreters)."""
    assert import_report["modules"][module] is None, import_report["modules"][module]


def test_core_depends_on_nothing_above_it():
    for name, pairs in _imports().items():
        if not name.startswith(f"{PACKAGE}.core"):
            continue
        for target, _ in pairs:
            assert target.startswith((f"{PACKAGE}.core", f"{PACKAGE}._validate",
                                      f"{PACKAGE}.errors")), f"{name} imports {target}"


def test_duration_formula_is_written_once():
    hits = []
    for name, text in _texts().items():
        for line in text.splitlines():
            code = line.split("#")[0]
            if "8.0 *" in code and "4.0 *" in code and "2.0 *" in code:
                hits.append(name)
    assert hits == [f"{PACKAGE}.core.profile"], hits


def test_ptp_plan_is_a_motion_plan():
    from scurve_ptp.motion.base import is_motion_plan

    # its own plan, not the shared fixture: nothing may have been computed on it yet
    plan = plan_ptp(load_robot("paper5dof"), [0.3, -0.2, 0.4, 0.1, 0.5], start=[0.0] * 5)
    assert is_motion_plan(plan) and "check" not in plan.__dict__  # no property computed
    assert isinstance(plan, MotionPlan)
    s = plan.sample(0.01)
    assert isinstance(s, Samples)
    t, q, v, a, j, sn = s  # still unpacks as a 6-tuple
    assert t[0] == 0.0 and t[-1] == plan.duration
    assert q.shape == (t.size, plan.robot.nq) and sn.shape == (t.size, plan.robot.nv)
    assert np.all(np.diff(plan.knots) > 0) and plan.knots[0] >= 0.0
    assert plan.peaks.shape == (plan.robot.nv, 4)
    assert plan.label.startswith("PTP, 4th order")


class _NotAPlan:
    duration = 1.0


@pytest.mark.parametrize("call", ["check", "plot", "html", "export"])
def test_consumers_refuse_what_is_not_a_motion_plan(call, tmp_path):
    from scurve_ptp import check_plan, plot_profiles, save_html
    from scurve_ptp.export import write

    thing = _NotAPlan()
    with pytest.raises(InvalidInputError, match="motion plan"):
        if call == "check":
            check_plan(thing)  # type: ignore[arg-type]
        elif call == "plot":
            plot_profiles(thing)
        elif call == "html":
            save_html(thing, tmp_path / "x.html")
        else:
            write(thing, tmp_path / "x.csv", dt=0.01)  # type: ignore[arg-type]
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("switch,expected", [(None, "1 passed, 1 skipped"),
                                             ("0", "1 passed, 1 skipped"), ("1", "2 passed")])
def test_slow_marker_follows_the_switch(switch, expected, tmp_path):
    """``@pytest.mark.slow`` runs only with ``SCURVE_PTP_SLOW=1`` (tests/conftest.py)."""
    import os
    import shutil

    shutil.copy(pathlib.Path(__file__).with_name("conftest.py"), tmp_path / "conftest.py")
    (tmp_path / "test_probe.py").write_text(
        "import pytest\n\n\ndef test_fast():\n    pass\n\n\n"
        "@pytest.mark.slow\ndef test_sweep():\n    pass\n", encoding="utf-8")
    env = {k: v for k, v in os.environ.items() if k != "SCURVE_PTP_SLOW"}
    if switch is not None:
        env["SCURVE_PTP_SLOW"] = switch
    res = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                          "--strict-markers", str(tmp_path)], capture_output=True, text=True,
                         timeout=120, env=env, cwd=tmp_path)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    assert expected in res.stdout, res.stdout[-2000:]
