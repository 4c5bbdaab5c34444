"""Stage ← motor file: resolve ``motor = "components/motors/P80FW.toml"`` and fill the stage fields.

A motor file (:mod:`lvmdo.propulsion.motors`) carries the thesis's stage data (Tables 4.5, 4.19):
propellant, stage structural mass, vacuum Isp, burn time, nozzle exit diameter, and either a
solid thrust table or a liquid engine's constant thrust. Fields the study gives win; the rest
come from the file. Paths are relative to the repository root (or absolute), or a bare motor
name looked up in ``components/motors``.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from lvmdo.propulsion.motors import MOTOR_DIR, load_motor

#: repository root: relative motor / C_D table paths are resolved from here
REPO_ROOT = MOTOR_DIR.parents[1]


def resolve_component(path: str, folder: Path) -> Path:
    """A component file: absolute, relative to the repository, or a bare name in ``folder``."""
    p = Path(path)
    for cand in (p, REPO_ROOT / p, folder / p, folder / f"{path}.toml"):
        if cand.is_file():
            return cand.resolve()
    avail = ", ".join(sorted(q.stem for q in folder.glob("*.toml")))
    raise ValueError(f"no file '{path}' (allowed: a path under the repository or one of {avail})")


@lru_cache(maxsize=64)
def motor_from_path(path: str):
    return load_motor(str(resolve_component(path, MOTOR_DIR)))


def fill_stage_from_motor(stage) -> None:
    """Set the stage's unset fields from its motor file (bypassing assignment validation)."""
    motor = motor_from_path(stage.motor)
    values = {"propellant_mass": motor.propellant_mass, "structural_mass": motor.stage_structural_mass,
              "isp": motor.isp_vac, "exit_area": motor.exit_area}
    if motor.t is not None:  # solid: the table sets T_vac(t); burn time for the checks only
        values["burn_time"] = motor.burn_time
    elif motor.thrust_vac_constant is not None:  # liquid: constant thrust, ṁ = T/(Isp g0) (Eq 4.9)
        values["thrust"] = motor.thrust_vac_constant
    for name, value in values.items():
        if getattr(stage, name) is None:
            object.__setattr__(stage, name, float(value))


def stage_table(stage):
    """The (tail-off untrimmed) thrust table of a solid-motor stage, or None."""
    if stage.motor is None:
        return None
    motor = motor_from_path(stage.motor)
    return motor.table if motor.t is not None else None
