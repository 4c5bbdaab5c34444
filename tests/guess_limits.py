"""α and qα of a guided-ascent guess recomputed at its recorded nodes (tests of the guess's α / qα
limits, thesis Eqs 4.81-4.82), with numpy and the spherical altitude |r| - R_e of Eq 4.41 (the
Vega studies' Earth model), not the guess's own functions."""
import math

import numpy as np

from lvmdo.constants import R_EQUATOR


def alpha_maxima(study, hist, phases=(0, 1)):
    """Largest α (rad) and q α (Pa rad) over the recorded nodes of the guess phases ``phases``
    (air-relative speed >= 1 m/s), each as a fraction of the phase's α_max / (q α)_max."""
    from lvmdo.trajectory.dynamics import density_function, relative_velocity

    density = density_function(study.environment, study.launch)
    a_frac = qa_frac = 0.0
    for k in phases:
        lim, h = study.phases[k].constraints, hist[k]
        for r, v, u in zip(h.r, h.v, h.u):
            vr = relative_velocity(r, v)
            speed = np.linalg.norm(vr)
            if speed < 1.0:
                continue
            alpha = math.acos(np.clip(u @ vr / (speed * np.linalg.norm(u)), -1.0, 1.0))
            q = 0.5 * density(np.linalg.norm(r) - R_EQUATOR) * speed**2
            a_frac = max(a_frac, alpha / lim.alpha_max)
            qa_frac = max(qa_frac, q * alpha / lim.q_alpha_max)
    return a_frac, qa_frac
