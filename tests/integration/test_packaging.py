"""A regular (non-editable) install ships the catalog and the example studies (issue 10, item 1).

The wheel is built from a clean copy of the sources (no stale ``build/``), installed with
``--no-deps`` into a fresh venv that sees the running interpreter's site-packages through a
``.pth`` line (the dependencies, without re-installing them; ``--system-site-packages`` would
give the base interpreter's, not this venv's), and run from an empty directory without
``PYTHONPATH``, so only the installed package can answer.
"""
import json
import os
import shutil
import site
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _run(args, cwd, timeout=120):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env.update(OPENMDAO_USE_MPI="0", OMP_NUM_THREADS="1", LVMDO_CACHE=str(Path(cwd) / ".cache"))
    p = subprocess.run([str(a) for a in args], cwd=cwd, capture_output=True, text=True, env=env, timeout=timeout)
    assert p.returncode == 0, f"{args}: rc {p.returncode}\n{p.stdout}\n{p.stderr}"
    return p


def _sources(tmp: Path) -> Path:
    """A clean copy of what a build needs (no build/, egg-info or __pycache__ of the checkout)."""
    src = tmp / "src"
    src.mkdir()
    for name in ("pyproject.toml", "setup.py", "README.md"):
        shutil.copy(ROOT / name, src / name)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for name in ("lvmdo", "components", "studies"):
        shutil.copytree(ROOT / name, src / name, ignore=ignore)
    return src


def _venv(tmp: Path) -> Path:
    """A venv (no pip of its own) whose python sees this interpreter's site-packages; its python."""
    venv = tmp / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", venv], cwd=tmp)
    py = venv / "bin" / "python"
    venv_site = Path(_run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], cwd=tmp).stdout.strip())
    (venv_site / "_lvmdo_test_deps.pth").write_text("\n".join(site.getsitepackages()) + "\n")
    return py


def _pip_install(py: Path, *args, cwd):
    _run([sys.executable, "-m", "pip", "--python", py, "install", "-q", "--no-deps", *args], cwd=cwd)


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(venv python, lvmdo script, empty working directory, wheel) of a fresh non-editable install."""
    tmp = tmp_path_factory.mktemp("pkg")
    src = _sources(tmp)
    dist = tmp / "dist"
    _run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", "-w", dist, src], cwd=tmp)
    wheel = next(dist.glob("lvmdo-*.whl"))
    py = _venv(tmp)
    _pip_install(py, wheel, cwd=tmp)
    work = tmp / "empty"
    work.mkdir()
    return py, py.parent / "lvmdo", work, wheel


def _shipped(folder: str) -> set[str]:
    return {p.stem for p in (ROOT / folder).glob("*.toml")}


@pytest.mark.slow
def test_wheel_carries_catalog_and_studies(installed):
    py, lvmdo, work, wheel = installed
    names = zipfile.ZipFile(wheel).namelist()
    for folder, where in (("components/motors", "lvmdo/catalog/components/motors"),
                          ("components/aero", "lvmdo/catalog/components/aero"), ("studies", "lvmdo/catalog/studies")):
        assert {f"{where}/{n}.toml" for n in _shipped(folder)} <= set(names), folder
    # every module of the source tree is in the wheel (namespace packages without __init__.py too)
    modules = {str(p.relative_to(ROOT)) for p in (ROOT / "lvmdo").rglob("*.py") if "__pycache__" not in p.parts}
    assert modules - set(names) == set()
    # the venv imports the installed copy, whose catalog is the package data
    out = _run([py, "-c", "import lvmdo, lvmdo.catalog as c; print(lvmdo.__file__); print(c.MOTOR_DIR)"], cwd=work)
    module, motor_dir = out.stdout.split()
    assert "site-packages" in module and motor_dir.endswith("lvmdo/catalog/components/motors")


@pytest.mark.slow
def test_installed_check_and_run_from_empty_directory(installed):
    py, lvmdo, work, _ = installed
    p = _run([lvmdo, "check", "taurus_sso"], cwd=work)  # a shipped example by name
    assert "ok (trajectory study 'taurus_sso')" in p.stdout
    # a copy of the study in another directory: its components/motors/X.toml resolve in the catalog
    copy = work / "taurus_copy.toml"
    copy.write_text((ROOT / "studies" / "taurus_sso.toml").read_text())
    assert "ok" in _run([lvmdo, "check", copy.name], cwd=work).stdout
    copy.unlink()
    # motors by name: Castor 120 fills the stage fields from its file (thesis Tables 4.19-4.20: m_p 49,005.2 kg)
    p = _run([py, "-c", "from lvmdo.study import load_study; s = load_study('taurus_sso', "
              "['vehicle.stages.0.motor=\"Castor120\"']); print(s.vehicle.stages[0].propellant_mass)"], cwd=work)
    assert float(p.stdout) == pytest.approx(49005.2, rel=1e-12)
    # a shipped staging example runs: thesis Table 3.2, GLOM 11508.4 kg
    p = _run([lvmdo, "run", "table3_2_2stage_150kg", "--quiet", "--json", "--out", work / "reports"], cwd=work)
    assert round(json.loads(p.stdout)["glom"], 1) == 11508.4
    listing = _run([lvmdo, "list"], cwd=work).stdout
    for name in _shipped("components/motors") | _shipped("components/aero") | _shipped("studies"):
        assert f"  {name} " in listing, name
    import lvmdo as src_lvmdo

    assert _run([lvmdo, "--version"], cwd=work).stdout.strip() == f"lvmdo {src_lvmdo.__version__}"
    assert sorted(os.listdir(work)) == ["reports"]  # nothing else written in the working directory


@pytest.mark.slow
def test_editable_install_uses_the_repository_folders(tmp_path):
    src = _sources(tmp_path)
    py = _venv(tmp_path)
    _pip_install(py, "--no-build-isolation", "-e", src, cwd=tmp_path)
    work = tmp_path / "empty"
    work.mkdir()
    out = _run([py, "-c", "import lvmdo.catalog as c; print(c.MOTOR_DIR); print(c.STUDIES_DIR)"], cwd=work)
    assert out.stdout.split() == [str(src / "components" / "motors"), str(src / "studies")]
    assert "ok" in _run([py.parent / "lvmdo", "check", "vega_leto"], cwd=work).stdout


@pytest.mark.slow
def test_installed_examples_run(installed):
    """examples/embed_staging_design.py and examples/embed_delta3.py against the wheel (not the
    checkout: the script's folder is on sys.path, not the repository root)."""
    import re

    py, _, work, _ = installed
    run_dir = work.parent / "examples_run"  # not the empty directory the test above inspects
    run_dir.mkdir()
    p = _run([py, "-c", "import lvmdo; print(lvmdo.__file__)"], cwd=run_dir)
    assert not Path(p.stdout.strip()).is_relative_to(ROOT)
    p = _run([py, ROOT / "examples" / "embed_staging_design.py"], cwd=run_dir)
    # thesis Table 3.2, first column: GLOM 11508.4 kg (printed to 0.1 kg)
    assert float(re.search(r"SLSQP on VehicleDesignGroup\): ([\d.]+) kg", p.stdout).group(1)) == pytest.approx(11508.4, abs=0.05)
    p = _run([py, ROOT / "examples" / "embed_delta3.py"], cwd=run_dir, timeout=900)
    # tests/integration/test_delta3.py's reference: the thesis / GPOPS Delta III optimum, 7529.70 kg
    assert float(re.search(r"final mass: ([\d.]+) kg", p.stdout).group(1)) == pytest.approx(7529.70, abs=0.01)
