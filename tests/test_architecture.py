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
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import scurve_ptp
from scurve_ptp import InvalidInputError, MotionPlan, Samples, load_robot, plan_ptp

SRC = pathlib.Path(scurve_ptp.__file__).resolve().parent
PACKAGE = "scurve_ptp"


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


def _imports(modules: dict[str, pathlib.Path]) -> dict[str, list[tuple[str, str | None]]]:
    """Per module, the (imported module, imported name or None) pairs of the package."""
    out: dict[str, list[tuple[str, str | None]]] = {}
    for name, path in modules.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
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


def test_core_imports_without_pinocchio_or_matplotlib():
    code = ("import sys; sys.modules['pinocchio'] = None; sys.modules['matplotlib'] = None; "
            "import scurve_ptp.core as c; import scurve_ptp; "
            "p = c.plan_axis(0, 1, 1, 2, 3, 4); print(p.duration)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=60)
    assert res.returncode == 0, res.stderr
    assert float(res.stdout) > 0


def test_no_private_name_crosses_a_module():
    modules = _modules()
    bad = []
    for name, pairs in _imports(modules).items():
        for target, imported in pairs:
            if imported is not None and imported.startswith("_") \
                    and not imported.startswith("__") and target != name:
                bad.append(f"{name} imports {target}.{imported}")
            if imported is None and target.rsplit(".", 1)[-1].startswith("_") \
                    and target not in (f"{PACKAGE}._validate",):
                bad.append(f"{name} imports the private module {target}")
    assert not bad, bad
    # attribute access to another module's private name: `mod._name`
    for name, path in modules.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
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
        for name, pairs in _imports(modules).items()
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


@pytest.mark.parametrize("module", sorted(m for m in _modules() if not m.endswith("__main__")))
def test_every_module_imports_first(module):
    """Each module imported alone, first, in a fresh interpreter (a cycle through a
    package __init__ shows up as an ImportError here)."""
    res = subprocess.run([sys.executable, "-c", f"import {module}"], capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]


def test_core_depends_on_nothing_above_it():
    modules = _modules()
    for name, pairs in _imports(modules).items():
        if not name.startswith(f"{PACKAGE}.core"):
            continue
        for target, _ in pairs:
            assert target.startswith((f"{PACKAGE}.core", f"{PACKAGE}._validate",
                                      f"{PACKAGE}.errors")), f"{name} imports {target}"


def test_duration_formula_is_written_once():
    hits = []
    for name, path in _modules().items():
        text = path.read_text(encoding="utf-8")
        for line in text.splitlines():
            code = line.split("#")[0]
            if "8.0 *" in code and "4.0 *" in code and "2.0 *" in code:
                hits.append(name)
    assert hits == [f"{PACKAGE}.core.profile"], hits


@pytest.fixture(scope="module")
def plan():
    robot = load_robot("paper5dof")
    return plan_ptp(robot, [0.3, -0.2, 0.4, 0.1, 0.5], start=[0.0] * 5)


def test_ptp_plan_is_a_motion_plan(plan):
    from scurve_ptp.motion.base import is_motion_plan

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
