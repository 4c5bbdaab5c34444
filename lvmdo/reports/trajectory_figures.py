"""The trajectory figure set (names, titles, relative drawing cost) without matplotlib.

:mod:`lvmdo.reports.trajectory_plots` draws them; the report and :func:`plot_groups` (how the
set is split over the plot workers of :mod:`lvmdo.reports.render`) only need the names.
"""
from __future__ import annotations

__all__ = ["PLOT_NAMES", "plot_groups"]

#: file stem -> title, in the order the plots are written
PLOT_NAMES = {
    "position": "ECI position",
    "velocity": "ECI inertial velocity",
    "controls": "thrust direction (controls u)",
    "mass": "mass",
    "altitude": "altitude",
    "speeds": "inertial and relative speed",
    "flight_path_angle": "flight path angle",
    "heading": "heading angle",
    "thrust_angles": "thrust direction angles relative to the velocity",
    "acceleration": "acceleration",
    "dynamic_pressure": "dynamic pressure",
    "heat_flux": "aerodynamic heat flux",
    "angle_of_attack": "angle of attack",
    "density": "air density",
    "orbit_elements": "osculating orbit elements",
    "ground_track": "ground track",
    "altitude_downrange": "altitude vs downrange",
}

#: drawing time relative to a single-axes plot (measured: the 2x4 orbit-elements grid ~5x)
_COST = {"orbit_elements": 5.0, "ground_track": 1.3, "altitude_downrange": 1.2}


def plot_groups(n: int) -> list[list[str]]:
    """Split :data:`PLOT_NAMES` into ``n`` (>= 1) groups of about equal drawing time (greedy,
    most expensive first); each group keeps the catalogue order.  Empty groups are dropped."""
    n = max(1, int(n))
    order = list(PLOT_NAMES)
    groups = [[] for _ in range(n)]
    load = [0.0] * n
    for stem in sorted(order, key=lambda s: -_COST.get(s, 1.0)):
        k = min(range(n), key=lambda i: load[i])
        groups[k].append(stem)
        load[k] += _COST.get(stem, 1.0)
    return [sorted(g, key=order.index) for g in groups if g]
