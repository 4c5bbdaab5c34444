"""The tree is ruff-clean under the rules in pyproject.toml ([tool.ruff]: pyflakes, pycodestyle,
isort, pydocstyle for the public API), so a change that leaves an unused import, an unsorted
import block or an undocumented public name of lvmdo.api fails the test run."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())


def _ruff() -> list[str]:
    exe = Path(sys.executable).with_name("ruff")
    if exe.is_file():
        return [str(exe)]
    found = shutil.which("ruff")
    if found is None:
        pytest.fail("ruff is not installed: pip install -e '.[test]'")
    return [found]


def test_ruff_clean():
    out = subprocess.run(_ruff() + ["check", "--output-format", "concise", "."], cwd=ROOT,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr


def test_ruff_finds_an_undocumented_public_api_name():
    # the rule is live: a public name of lvmdo.api without a docstring is reported (D103), given
    # as lvmdo/api.py's text on stdin (nothing written); the same text elsewhere is not checked for it
    src = (ROOT / "lvmdo" / "api.py").read_text()
    bad = src.replace('__all__ = [', '__all__ = ["undocumented_public", ', 1) + "\n\ndef undocumented_public():\n    return 1\n"
    found = {}
    for name in ("lvmdo/api.py", "lvmdo/cli.py"):
        out = subprocess.run(_ruff() + ["check", "--output-format", "concise", "--stdin-filename", name, "-"],
                             cwd=ROOT, input=bad, capture_output=True, text=True)
        found[name] = "D103 Missing docstring in public function" in out.stdout
    assert found == {"lvmdo/api.py": True, "lvmdo/cli.py": False}
