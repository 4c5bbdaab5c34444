"""``[driver]`` checks that need the optimizer itself: is it installed, does it know each setting.

``driver.settings`` keys go to the driver's OpenMDAO options when it has one of that name (the
option's own validator checks the value) and otherwise to the optimizer
(:func:`lvmdo.drivers.make_driver`). IPOPT settings are checked by IPOPT: each is set on a
throw-away ``cyipopt.Problem`` with ``add_option``, and IPOPT's own message (printed on the C
stdout, captured here) says whether the name is unknown, of the wrong type or out of range.
SLSQP settings are checked against the option names scipy documents
(``scipy.optimize.show_options``). SNOPT settings are passed through unchecked.
"""
from __future__ import annotations

import difflib
import os
import re
import sys
import tempfile
from functools import lru_cache

import numpy as np

from lvmdo.drivers.names import DriverError, ipopt_value, pyoptsparse_available, validate_driver_name
from lvmdo.errors import StudyError


def check_driver(spec) -> None:
    """Raise StudyError for a driver that is not installed or a setting it rejects."""
    canon = validate_driver_name(spec.name)  # the schema has checked the name already
    if canon.startswith("pyoptsparse:") and not pyoptsparse_available():
        raise StudyError("driver.name", f"'{spec.name}' needs pyOptSparse, which is not installed "
                         "(conda install -c conda-forge pyoptsparse)", "ipopt, slsqp")
    if not spec.settings:
        return
    # deferred: make_driver imports openmdao.api (0.5 s); `lvmdo check` pays it only for driver.settings
    from lvmdo.drivers.factory import make_driver

    try:
        driver = make_driver(spec.name, coloring=False)
    except DriverError as exc:
        raise StudyError("driver.name", str(exc)) from None
    for key, value in spec.settings.items():
        field = f"driver.settings.{key}"
        known = key in driver.options
        if known:
            try:
                driver.options[key] = value
            except (TypeError, ValueError) as exc:
                raise StudyError(field, _one_line(str(exc))) from None
        if canon in ("ipopt", "pyoptsparse:IPOPT"):
            problem = ipopt_option_problem(key, value)
            # a driver option that is not an IPOPT option (print_results, ...) is the driver's alone
            if problem is not None and not (known and "has no option" in problem[0]):
                raise StudyError(field, *problem)
        elif canon == "slsqp" and key not in slsqp_option_names():
            raise StudyError(field, f"not an SLSQP option or a {type(driver).__name__} option",
                             ", ".join(sorted(set(slsqp_option_names()) | set(driver.options))))


def _one_line(text: str) -> str:
    return " ".join(text.split())


@lru_cache(maxsize=1)
def slsqp_option_names() -> tuple[str, ...]:
    """The options scipy's SLSQP documents, plus OpenMDAO's keep_feasible_bounds."""
    from scipy.optimize import show_options  # deferred: only for SLSQP settings

    doc = show_options("minimize", "SLSQP", disp=False).split("Returns\n-------")[0]
    return tuple(re.findall(r"^(\w+) : ", doc, flags=re.M)) + ("keep_feasible_bounds",)


@lru_cache(maxsize=1)
def _probe():
    return _probe_problem()


def _probe_problem():
    """A one-variable cyipopt problem on which options are tried (never solved, but for the docs)."""
    import cyipopt  # deferred: loads the IPOPT library, only when IPOPT settings are checked

    class _Zero:
        def objective(self, x):
            return 0.0

        def gradient(self, x):
            return np.zeros(1)

    return cyipopt.Problem(n=1, m=0, problem_obj=_Zero(), lb=[0.0], ub=[1.0])


@lru_cache(maxsize=1)
def ipopt_option_names() -> tuple[str, ...]:
    """The option names IPOPT documents (``print_options_documentation``, advanced ones too)."""
    nlp = _probe_problem()
    for key, value in (("print_options_documentation", "yes"), ("print_advanced_options", "yes"),
                       ("max_iter", 0), ("sb", "yes")):
        nlp.add_option(key, value)
    _, text = _captured_c_stdout(lambda: nlp.solve(np.array([0.5])))
    return tuple(re.findall(r"^([A-Za-z][A-Za-z0-9_]*)\s{2,}\S", text, flags=re.M))


def _captured_c_stdout(fn) -> tuple[object, str]:
    """Run ``fn()`` with file descriptor 1 sent to a temporary file; (its result or exception, text)."""
    sys.stdout.flush()
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        saved = os.dup(1)
        os.dup2(tmp.fileno(), 1)
        try:
            try:
                out = fn()
            except Exception as exc:  # cyipopt raises TypeError for any rejected option
                out = exc
        finally:
            os.dup2(saved, 1)
            os.close(saved)
        tmp.seek(0)
        return out, tmp.read().decode(errors="replace")


def ipopt_option_problem(key: str, value) -> tuple[str, str | None] | None:
    """None if IPOPT accepts ``key = value``, else (problem, allowed) from IPOPT's message."""
    import cyipopt  # deferred: loads the IPOPT library, only when IPOPT settings are checked

    out, text = _captured_c_stdout(lambda: _probe().add_option(key, ipopt_value(value)))
    if not isinstance(out, Exception):
        return None
    version = ".".join(map(str, cyipopt.IPOPT_VERSION))
    if "It is not a valid option" in text:
        close = difflib.get_close_matches(key, ipopt_option_names(), n=3, cutoff=0.6)
        allowed = ("an IPOPT option name, e.g. " + ", ".join(close) if close
                   else "an IPOPT option name (IPOPT's options reference)")
        return f"IPOPT {version} has no option '{key}'", allowed
    m = re.search(r"of type\s+(\w[\w ]*?), not of type (\w+)", text)
    if m:
        return f"{value!r} is a {m.group(2)}, IPOPT's {key} is an {m.group(1)} option", _ipopt_range(key, text)
    return f"IPOPT {version} rejects {value!r}", _ipopt_range(key, text)


def _ipopt_range(key: str, text: str) -> str | None:
    """The allowed values from IPOPT's option documentation block (settings or numeric range)."""
    if "Valid Settings:" in text:
        block = text.split("Valid Settings:", 1)[1].split("Default:", 1)[0]
        names = [line.split()[0] for line in block.strip().splitlines() if line.strip()]
        return ", ".join(names) or None
    m = re.search(r"^(\S+ <=?) \((\S+)\) (<=? \S+)$", text, flags=re.M)  # e.g. "0 < (1e-08) <= +inf"
    if m:
        return f"{m.group(1)} {key} {m.group(3)}, default {m.group(2)}"
    return None
