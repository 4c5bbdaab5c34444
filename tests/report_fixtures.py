"""Shared pieces of the report tests: a small synthetic trajectory result (a Kepler GTO arc in
two phases, tests/unit/test_post_derived.py) and headless Chromium."""
import math
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent / "unit"))  # tests/unit/test_post_derived.py (also for subprocesses)
import pytest  # noqa: E402
from test_post_derived import GTO, keplerian_solution  # noqa: E402

from lvmdo.result import Result  # noqa: E402

DEG = math.pi / 180.0
ROOT = Path(__file__).resolve().parents[1]
STUDY = ROOT / "studies" / "delta3_gto.toml"


def synthetic_result(status="optimal", n=21):
    sol, _ = keplerian_solution(n=n)
    last = sol.phases[-1]
    summary = {
        "status": status, "objective": float(last["m"][-1]), "objective_kind": "max_final_mass",
        "final_mass": float(last["m"][-1]), "payload_mass": sol.payload_mass,
        "remaining_propellant": float(last["m"][-1]) - sol.payload_mass - sol.final_dry_mass,
        "glom": 9000.0, "final_time": float(last["time"][-1]),
        "phases": [{"name": p.name, "t0": float(p["time"][0]), "tf": float(p["time"][-1]),
                    "m0": float(p["m"][0]), "mf": float(p["m"][-1])} for p in sol.phases],
        "orbit": {"a": GTO["a"], "e": GTO["e"], "i": 28.5, "raan": 269.8, "argp": 130.5, "ta": 20.0},
        "nlp": {"driver": "ipopt", "iterations": 7 if status == "optimal" else 500, "n_vars": 100, "n_cons": 80,
                "max_violation": 1e-10 if status == "optimal" else 3.25e-2, "wall_time": 0.5,
                "message": "Optimal" if status == "optimal" else "Maximum Number of Iterations Exceeded."},
        "resimulation_error": {"success": True, "position_error": 3.5},
        "study": "delta3_gto", "kind": "trajectory",
    }
    return Result("trajectory", status, summary,
                  {"solution": sol, "resimulation": {"success": True, "position_error": 3.5,
                                                     "final_state": {"m": 5000.0}}})


def chromium():
    """Path of a chromium binary, or None."""
    return shutil.which("chromium") or shutil.which("chromium-browser")


def run_chromium(url_or_path, *, screenshot=None, dump_dom=False, size=(1200, 3000), timeout=180):
    exe = chromium()
    profile = tempfile.mkdtemp(prefix="lvmdo-chromium-")
    args = [exe, "--headless", "--disable-gpu", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            f"--user-data-dir={profile}", f"--window-size={size[0]},{size[1]}", "--hide-scrollbars",
            "--virtual-time-budget=10000", "--enable-logging=stderr", "--v=0"]
    if os.geteuid() == 0:
        args.append("--no-sandbox")
    if screenshot is not None:
        args.append(f"--screenshot={screenshot}")
    if dump_dom:
        args.append("--dump-dom")
    url = str(url_or_path) if str(url_or_path).startswith("file:") else Path(url_or_path).resolve().as_uri()
    try:
        return subprocess.run(args + [url], capture_output=True, text=True, timeout=timeout)
    finally:
        shutil.rmtree(profile, ignore_errors=True)


PROBE = """<script>
window.addEventListener('load', () => {
  const imgs = Array.from(document.images);
  document.body.setAttribute('data-probe', JSON.stringify({
    n: imgs.length, complete: imgs.every(i => i.complete),
    sizes: imgs.map(i => [i.naturalWidth, i.naturalHeight]),
    missing: document.querySelectorAll('.missing').length}));
});
</script>"""


@pytest.fixture(scope="module")
def have_chromium():
    if chromium() is None:
        subprocess.run("command -v chromium >/dev/null || (apt-get update -qq && apt-get install -y -qq chromium)",
                       shell=True, capture_output=True, timeout=900)
    if chromium() is None:
        pytest.skip("chromium is not installed and could not be installed (apt-get install chromium)")
    return chromium()


def page_errors(stderr: str) -> list[str]:
    """Chromium's log lines that mean the page did not load cleanly (script error, failed load)."""
    return [ln for ln in stderr.splitlines() if "CONSOLE" in ln or "Failed to load" in ln
            or "Uncaught" in ln or "net::ERR" in ln]
