"""The lvmdo command line as the tests run it: a fresh ``python -m lvmdo`` process (serial, one
BLAS thread) from the repository root."""
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run_lvmdo(*args, timeout=900):
    env = dict(os.environ, OPENMDAO_USE_MPI="0", OMP_NUM_THREADS="1")
    return subprocess.run([sys.executable, "-m", "lvmdo", *args], cwd=ROOT, capture_output=True, text=True,
                          env=env, timeout=timeout)


def set_args(overrides):
    """``--set`` arguments of a list of overrides."""
    return [a for o in overrides for a in ("--set", o)]


def sens_summary(study, out, overrides, timeout=1800):
    """summary.json of ``lvmdo sens STUDY --check`` with ``--set`` overrides (asserts exit 0)."""
    import json

    p = run_lvmdo("sens", study, "--check", "--json", "--quiet", "--out", str(out), *set_args(overrides),
                  timeout=timeout)
    assert p.returncode == 0, p.stderr[-3000:]
    return json.loads(p.stdout)


def sens_parameter(summary, name):
    """The entry of sensitivity parameter ``name`` in a sens run's summary."""
    return next(p for p in summary["sensitivity"]["parameters"] if p["name"] == name)


def coarse_delta3_doe(name: str, payloads) -> str:
    """A DOE study file's text: the Delta III GTO mission (studies/delta3_gto.toml) at 2 segments a
    phase, one case per payload mass [kg], no warm starts and no per-case reports (the quiet-output
    tests of the serial and the MPI DOE)."""
    return (f'[study]\nname = "{name}"\nkind = "doe"\n[doe]\nbase = "delta3_gto.toml"\nmethod = "list"\n'
            'warm_start = false\ncase_reports = false\n[doe.set]\n'
            + "".join(f'"phases.{k}.segments" = 2\n' for k in range(4))
            + "".join(f'[[doe.cases]]\n"vehicle.payload_mass" = [{m}, "kg"]\n' for m in payloads))
