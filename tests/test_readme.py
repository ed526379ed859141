"""The README's minimal snippet runs, and CI runs exactly the README's commands."""

from __future__ import annotations

import os
import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
CI = ROOT / ".ci" / "run"


def _sections(text: str) -> list[tuple[str, str]]:
    """(heading, body) of every markdown heading outside code fences."""
    out: list[tuple[str, list[str]]] = []
    fence = False
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            fence = not fence
        if not fence and re.match(r"^#{1,6}\s", line):
            out.append((line.lstrip("#").strip(), []))
        elif out:
            out[-1][1].append(line)
    return [(h, "\n".join(b)) for h, b in out]


def _first_block(body: str, lang: str) -> str | None:
    m = re.search(rf"^```{lang}[^\n]*\n(.*?)^```", body, re.S | re.M)
    return m.group(1) if m else None


def _section_block(heading_word: str, lang: str, *, exact: str | None = None) -> str | None:
    for heading, body in _sections(README.read_text()):
        if (exact is not None and heading == exact) or (
                exact is None and heading_word.lower() in heading.lower()):
            block = _first_block(body, lang)
            if block is not None:
                return block
    return None


def _commands(block: str) -> list[str]:
    return [ln.strip() for ln in block.splitlines()
            if ln.strip() and not ln.strip().startswith("#")]


def _minimal_blocks() -> list[str]:
    for heading, body in _sections(README.read_text()):
        if "minimal" in heading.lower():
            return re.findall(r"^```python[^\n]*\n(.*?)^```", body, re.S | re.M)
    return []


@pytest.mark.parametrize("k", [0, 1, 2])
def test_minimal_snippets_run(tmp_path, k):
    """Every ```python block under the README's 'Minimal' heading runs as it is."""
    blocks = _minimal_blocks()
    assert len(blocks) >= 3, "README's 'Minimal example' should show robot, URDF and core snippets"
    script = tmp_path / "readme_snippet.py"
    script.write_text(blocks[k])
    env = dict(os.environ, MPLBACKEND="Agg", SCURVE_PTP_OUT=str(tmp_path))
    res = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, f"README snippet failed:\n{res.stdout}\n{res.stderr}"


def _ci_runs(cmd: str, ci_lines: list[str]) -> bool:
    # the command itself, optionally followed by shell plumbing (|| rc=$?, ;, &&), nothing else
    pat = re.compile(re.escape(cmd) + r"\s*(\|\||&&|;|$)")
    return any(pat.match(line) for line in ci_lines)


@pytest.mark.parametrize("heading", ["Install and run the demo", "Run the tests"])
def test_ci_runs_the_readme_commands(heading):
    block = _section_block(heading, "bash", exact=heading)
    assert block is not None, f"README has no ```bash block under '## {heading}'"
    cmds = _commands(block)
    assert cmds, f"README '## {heading}' block is empty"
    ci_lines = [ln.strip() for ln in CI.read_text().splitlines()]
    for cmd in cmds:
        assert _ci_runs(cmd, ci_lines), f".ci/run does not run the README command: {cmd}"


def test_readme_first_command_installs_and_runs_the_demo():
    """The first command is one line: venv, install, and the demo on its embedded default."""
    block = _section_block("Install and run the demo", "bash", exact="Install and run the demo")
    assert block is not None
    cmds = _commands(block)
    assert len(cmds) == 1, cmds
    assert cmds[0].startswith("python3 -m venv .venv && .venv/bin/pip install")
    assert cmds[0].endswith("&& .venv/bin/scurve-ptp demo")


@pytest.mark.parametrize("heading", ["Any state to any state", "Straight lines (LIN)",
                                     "Collisions", "Detours", "Export",
                                     "Programs: blended sequences"])
def test_section_snippets_run(tmp_path, heading):
    """The python blocks of the state-to-state, LIN and collision sections run as they are."""
    blocks = [re.findall(r"^```python[^\n]*\n(.*?)^```", body, re.S | re.M)
              for h, body in _sections(README.read_text()) if h == heading]
    assert blocks and blocks[0], f"README has no python block under '## {heading}'"
    for k, code in enumerate(blocks[0]):
        script = tmp_path / f"snippet_{k}.py"
        script.write_text(code)
        res = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True,
                             text=True, timeout=600, env=dict(os.environ, MPLBACKEND="Agg"))
        assert res.returncode == 0, f"README snippet failed:\n{res.stdout}\n{res.stderr}"


def test_layout_names_are_importable_from_the_package():
    """'Layout and names' says its functions and classes import from ``scurve_ptp``: every
    `name` of that paragraph (not a module path, not a keyword value) is an attribute."""
    import scurve_ptp

    body = dict(_sections(README.read_text()))["Layout and names"].split("\n\n")[0]
    names = [n for n in re.findall(r"`([A-Za-z_][A-Za-z0-9_]*)`", body) if n != "scurve_ptp"]
    assert {"plan_ptp", "write", "save_html", "check_plan"} <= set(names), names
    missing = [n for n in names if not hasattr(scurve_ptp, n)]
    assert not missing, f"README says importable from scurve_ptp, but not: {missing}"
