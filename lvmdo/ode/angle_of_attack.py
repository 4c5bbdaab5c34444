"""Total angle of attack between the thrust direction u and the air-relative velocity.

The thesis splits it into alpha = theta - gamma and beta = psi - chi (Eqs. 4.3-4.4) in
the vertical and horizontal planes; for the path constraints (Sec. 4.1.4.3.2-3) the
total angle between u and v_rel is used here:

    alpha = atan2(|u x v_rel|, u . v_rel)

alpha is undefined at v_rel = 0 (lift-off) and |u x v_rel| has a kink at alpha = 0, so
a regularised form is computed, with eps = ALPHA_EPS_VREL (m/s):

    alpha = atan2(sqrt(|u x v_rel|^2 + eps^2) - eps, u . v_rel + eps)

which gives alpha = 0 exactly at v_rel = 0 and for u parallel to v_rel, smooth partials
everywhere (zero at v_rel = 0), and differs from the true angle by O(eps/|v_rel|) rad.
q_alpha = q * alpha (bending-moment indicator, Sec. 4.1.4.3.3).
"""
import numpy as np
import openmdao.api as om

from lvmdo.constants import ALPHA_EPS_VREL
from lvmdo.numerics import vec_to_scalar


def _atan2_nonneg(y, x):
    """atan2(y, x) for y >= 0, written with arctan so that it is complex-step safe."""
    first = x.real >= y.real  # angle in [0, pi/4] (x > 0 there, unless x = y = 0)
    x_safe = np.where(first & (x.real != 0.0), x, 1.0)
    y_safe = np.where(first, 1.0, y)
    with np.errstate(divide='ignore'):  # y = 0 with x < 0 (antiparallel): arctan(-inf)
        return np.where(first, np.arctan(y / x_safe) * (x.real != 0.0),
                        0.5 * np.pi - np.arctan(x / y_safe))


def angle_of_attack(u, v_rel, eps=ALPHA_EPS_VREL, jac=True):
    """Regularised total angle of attack (module docstring) for (n, 3) u, v_rel.

    Returns ``(alpha, dalpha/du, dalpha/dv_rel)`` ((n,), (n, 3), (n, 3); None if not ``jac``).
    """
    w = np.cross(u, v_rel)
    big_s = np.sqrt(np.sum(w * w, axis=-1) + eps ** 2)
    x = np.sum(u * v_rel, axis=-1) + eps
    y = big_s - eps
    alpha = _atan2_nonneg(y, x)
    if not jac:
        return alpha, None, None
    den = x ** 2 + y ** 2
    # d atan2(y, x) = (x dy - y dx) / (x^2 + y^2);  dx/du = v, dx/dv = u,
    # dy/du = (v x w)/S, dy/dv = (w x u)/S  with w = u x v.
    dy_du = np.cross(v_rel, w) / big_s[..., None]
    dy_dv = np.cross(w, u) / big_s[..., None]
    da_du = (x[..., None] * dy_du - y[..., None] * v_rel) / den[..., None]
    da_dv = (x[..., None] * dy_dv - y[..., None] * u) / den[..., None]
    return alpha, da_du, da_dv


class AngleOfAttackComp(om.ExplicitComponent):

    def initialize(self):
        self.options.declare('num_nodes', types=int)
        self.options.declare('eps', default=ALPHA_EPS_VREL, types=float, desc='m/s')

    def setup(self):
        nn = self.options['num_nodes']
        ar = np.arange(nn)
        self.add_input('u', val=np.tile([1.0, 0.0, 0.0], (nn, 1)), units=None,
                       desc='thrust direction (ECI)')
        self.add_input('v_rel', shape=(nn, 3), units='m/s', desc='air-relative velocity')
        self.add_input('q', shape=(nn,), units='Pa', desc='dynamic pressure')
        self.add_output('alpha', shape=(nn,), units='rad', desc='total angle of attack')
        self.add_output('q_alpha', shape=(nn,), units='Pa*rad', desc='q * alpha')
        rows, cols = vec_to_scalar(nn)
        self.declare_partials(['alpha', 'q_alpha'], ['u', 'v_rel'], rows=rows, cols=cols)
        self.declare_partials('q_alpha', 'q', rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        alpha = angle_of_attack(inputs['u'], inputs['v_rel'], self.options['eps'], jac=False)[0]
        outputs['alpha'] = alpha
        outputs['q_alpha'] = inputs['q'] * alpha

    def compute_partials(self, inputs, partials):
        alpha, da_du, da_dv = angle_of_attack(inputs['u'], inputs['v_rel'], self.options['eps'])
        q = inputs['q'][:, None]
        partials['alpha', 'u'] = da_du.ravel()
        partials['alpha', 'v_rel'] = da_dv.ravel()
        partials['q_alpha', 'u'] = (q * da_du).ravel()
        partials['q_alpha', 'v_rel'] = (q * da_dv).ravel()
        partials['q_alpha', 'q'] = alpha
