"""Stage ← motor file: resolve ``motor = "P80FW"`` (or a path) and fill the stage fields.

A motor file (:mod:`lvmdo.propulsion.motors`) carries the thesis's stage data (Tables 4.5, 4.19):
propellant, stage structural mass, vacuum Isp, burn time, nozzle exit diameter, and either a
solid thrust table or a liquid engine's constant thrust. Fields the study gives win; the rest
come from the file. A reference is a catalog name (``"P80FW"``) or a path
(:func:`lvmdo.catalog.resolve_component`); the validated study holds the absolute path.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from lvmdo import catalog
from lvmdo.propulsion.motors import MOTOR_DIR, load_motor

#: root of relative motor / C_D table paths (the repository, or the installed catalog)
REPO_ROOT = catalog.CATALOG_ROOT


def resolve_component(path: str, folder: Path = MOTOR_DIR, search_dirs=()) -> Path:
    """A component file of ``folder`` (MOTOR_DIR or AERO_DIR): a path or a catalog name.

    Raises ValueError (:class:`lvmdo.catalog.UnknownComponent`) listing the names.
    """
    kind = next(k for k, d in catalog.KINDS.items() if Path(folder) == d)
    return catalog.resolve_component(path, kind, search_dirs)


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
    """The (tail-off untrimmed) thrust table of a solid-motor stage, or None; with the stage's
    ``thrust_scale`` k and ``burn_time_scale`` c it is k T(t / c)."""
    if stage.motor is None:
        return None
    motor = motor_from_path(stage.motor)
    if motor.t is None:
        return None
    k, c = getattr(stage, "thrust_scale", 1.0), getattr(stage, "burn_time_scale", 1.0)
    if k == 1.0 and c == 1.0:
        return motor.table
    tab = motor.table  # k T(t / c)
    return type(tab)(tab.t * c, tab.thrust_vac * k, t_cut=tab.t_cut * c)
