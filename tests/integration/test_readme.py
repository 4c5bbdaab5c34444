"""Every fenced code block of README.md is executed, and the numbers it shows are checked.

Conventions of the README's blocks: a ``bash`` block is one command per line (``lvmdo ...`` runs this
checkout's lvmdo, ``python -m lvmdo`` with the repository on PYTHONPATH, in a temporary directory);
a ``python`` block runs whole in a subprocess. A comment line starting with ``# →`` after a command
(or anywhere in a python block) is what it prints: every number on that line must appear in the
command's output. Two blocks are not run here but compared with ``.ci/run``, which runs them on a
fresh clone: the set-up block (its two commands, the project rule: the README's first two commands
are the whole set-up and CI runs exactly those) and the manual's build command.
"""
from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

#: the repository root, wherever under tests/ this file sits
ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())
README = (ROOT / "README.md").read_text()
CI = (ROOT / ".ci" / "run").read_text()
BLOCKS = [(m.group(1), m.group(2)) for m in re.finditer(r"^```(\w*)\n(.*?)^```", README, re.M | re.S)]
NUMBER = re.compile(r"-?\d[\d,]*(?:\.\d+)?")
SETUP, DOCS = BLOCKS[0][1], next(code for lang, code in BLOCKS if "sphinx-build" in code)
RUN = [(lang, code) for lang, code in BLOCKS if code not in (SETUP, DOCS)]


def _env():
    return {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])),
            "OPENMDAO_USE_MPI": "0", "MPLBACKEND": "Agg"}


def _expected(comment: str) -> list[str]:
    return NUMBER.findall(comment)


def _commands(code: str) -> list[tuple[str, list[str]]]:
    """(command line, the numbers of its '# →' lines) of a bash block."""
    out = []
    for line in code.splitlines():
        text = line.strip()
        if text.startswith("# →"):
            out[-1][1].extend(_expected(text))
        elif text and not text.startswith("#"):
            out.append((text, []))
    return out


def test_readme_is_a_users_readme():
    lines = README.splitlines()
    assert len(lines) <= 200, len(lines)
    assert not re.search(r"\b20\d\d-\d\d-\d\d\b", README), "dated measurements belong in benchmarks/README.md"
    assert not re.search(r"\bissues? \d+", README, re.I), "issue numbers belong in CHANGELOG.md / git log"
    assert {lang for lang, _ in BLOCKS} <= {"bash", "python"}, "a block this test would not run"


def test_setup_commands_are_the_ones_ci_runs():
    setup = [line for line in SETUP.splitlines() if line.strip()]
    assert len(setup) == 2 and setup[0].startswith("python3 -m venv .venv")
    # .ci/run: `$PY -m venv .venv && ...` (PY=python3 by default), then the tests, word for word
    ci = [line for line in CI.splitlines() if line and not line.startswith(("#", " "))]
    assert setup[0].replace("python3 ", "$PY ", 1) in ci
    assert setup[1] in ci
    assert ci.index(setup[1]) == ci.index(setup[0].replace("python3 ", "$PY ", 1)) + 1


def test_docs_build_command_is_the_one_ci_runs():
    (line,) = [s for s in DOCS.splitlines() if s.strip()]
    assert "-W --keep-going" in line
    assert line in CI.splitlines()
    assert CI.index(line) > CI.index(SETUP.splitlines()[1])   # after the tests


@pytest.mark.parametrize("index", range(len(RUN)))
def test_readme_block_runs_and_prints_its_numbers(index, tmp_path):
    lang, code = RUN[index]
    if lang == "python":
        done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=_env(), capture_output=True,
                              text=True, timeout=900)
        assert done.returncode == 0, done.stderr[-3000:]
        shown = [n for line in code.splitlines() if line.strip().startswith("# →") for n in _expected(line)]
        assert shown, "a python block shows what it prints"
        for number in shown:
            assert number in done.stdout, (number, done.stdout[-2000:])
        return
    commands = _commands(code)
    assert commands and all(cmd.startswith("lvmdo ") for cmd, _ in commands)
    for cmd, shown in commands:
        args = [sys.executable, "-m", "lvmdo", *shlex.split(cmd, comments=True)[1:]]
        done = subprocess.run(args, cwd=tmp_path, env=_env(), capture_output=True, text=True, timeout=900)
        assert done.returncode == 0, (cmd, done.stderr[-3000:])
        output = done.stdout + done.stderr
        assert shown, f"{cmd}: the README shows what it prints"
        for number in shown:
            assert number in output, (cmd, number)
