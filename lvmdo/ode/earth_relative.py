"""Earth-relative quantities: altitude over the spherical Earth and air-relative velocity.

h = |r| - Re (spherical Earth, thesis Eq. 4.41 "h = r - Re"),
v_rel = v - omega_e x r with omega_e = omega k (thesis Eq. 4.16).
"""
import numpy as np
import openmdao.api as om

from lvmdo.constants import OMEGA_EARTH, R_EQUATOR
from lvmdo.earth.geodesy import geodetic_height
from lvmdo.numerics import skew, vec_diag, vec_to_scalar


def spherical_altitude(r, earth_radius=R_EQUATOR, jac=True):
    """(h, dh/dr) = (|r| - R, r/|r|) for positions r (n, 3)."""
    rn = np.sqrt((r * r).sum(-1))
    return rn - earth_radius, (r / rn[..., None] if jac else None)


def altitude(r, model="spherical", earth_radius=R_EQUATOR, jac=True):
    """(h, dh/dr) over the Earth model: ``'spherical'`` |r| − R (Eq 4.41) or ``'geodetic'`` the
    height above the WGS-84 ellipsoid (:func:`lvmdo.earth.geodesy.geodetic_height`, the
    oblate launch site of App C.3)."""
    if model == "geodetic":
        return geodetic_height(r, jac)
    return spherical_altitude(r, earth_radius, jac)


def wind_velocity(r, speed: float, toward: float, jac=True):
    """(w, dw/dr): a horizontal wind of ``speed`` (m/s) blowing toward the azimuth ``toward`` (rad,
    from north, clockwise) at positions r (n, 3) in ECI: w = speed (cos A ê_N + sin A ê_E), with
    the local east ê_E = ẑ × r / |ẑ × r| and north ê_N = r̂ × ê_E (the Earth-fixed air moves with
    the Earth, Eq 4.16, and the wind with respect to it). The air-relative velocity is then
    v − ω × r − w. dw/dr (n, 3, 3) analytic: dê_E = (I − ê_E ê_Eᵀ) P / ρ with P = d(ẑ × r)/dr,
    ρ = |ẑ × r|; dê_N = [r̂]× dê_E − [ê_E]× (I − r̂ r̂ᵀ)/|r|. Not defined on the polar axis."""
    r = np.asarray(r)  # complex inputs pass (the complex-step check of dw/dr)
    p = np.stack([-r[:, 1], r[:, 0], np.zeros(r.shape[0])], -1)
    rho = np.sqrt((p * p).sum(-1))
    east = p / rho[:, None]
    rn = np.sqrt((r * r).sum(-1))
    rhat = r / rn[:, None]
    north = np.cross(rhat, east)
    ca, sa = np.cos(toward), np.sin(toward)
    w = speed * (ca * north + sa * east)
    if not jac:
        return w, None
    eye = np.eye(3)[None]
    P = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])[None]
    d_east = (eye - east[:, :, None] * east[:, None, :]) @ P / rho[:, None, None]
    d_rhat = (eye - rhat[:, :, None] * rhat[:, None, :]) / rn[:, None, None]
    d_north = skew(rhat) @ d_east - skew(east) @ d_rhat
    return w, speed * (ca * d_north + sa * d_east)


def rotation_matrix(omega=OMEGA_EARTH):
    """W with v_rel = v + W r, i.e. W r = -omega k x r = omega (r_y, -r_x, 0) (Eq 4.16)."""
    return np.array([[0.0, omega, 0.0], [-omega, 0.0, 0.0], [0.0, 0.0, 0.0]])


def relative_velocity(r, v, omega=OMEGA_EARTH):
    """v_rel = v - omega k x r (Eq 4.16) for (n, 3) arrays; d/dv = I, d/dr = :func:`rotation_matrix`."""
    v_rel = v.copy()
    v_rel[..., 0] = v[..., 0] + omega * r[..., 1]
    v_rel[..., 1] = v[..., 1] - omega * r[..., 0]
    return v_rel


def vector_norm(x, jac=True):
    """(|x|, x/|x|) for (n, 3) vectors, with the zero subgradient at x = 0 (|v_rel| at lift-off)."""
    n = np.sqrt((x * x).sum(-1))
    if not jac:
        return n, None
    safe = np.where(np.real(n) > 0.0, n, 1.0)
    return n, x / safe[..., None]


class EarthRelativeComp(om.ExplicitComponent):
    """h, v_rel and |v_rel| from the ECI state (r, v)."""

    def initialize(self):
        self.options.declare('num_nodes', types=int)
        self.options.declare('earth_radius', default=R_EQUATOR, types=float, desc='m')
        self.options.declare('omega_earth', default=OMEGA_EARTH, types=float, desc='rad/s')
        self.options.declare('altitude', default='spherical', values=('spherical', 'geodetic'),
                             desc='h over the sphere of earth_radius or over the WGS-84 ellipsoid')

    def setup(self):
        nn = self.options['num_nodes']
        w = self.options['omega_earth']
        r0 = np.tile([R_EQUATOR, 0.0, 0.0], (nn, 1))
        self.add_input('r', val=r0, shape=(nn, 3), units='m', desc='ECI position')
        self.add_input('v', shape=(nn, 3), units='m/s', desc='ECI velocity')
        self.add_output('h', shape=(nn,), units='m', desc='altitude over the spherical Earth')
        self.add_output('v_rel', shape=(nn, 3), units='m/s', desc='air-relative velocity (ECI axes)')
        self.add_output('v_rel_mag', shape=(nn,), units='m/s', desc='air-relative speed')

        rows, cols = vec_to_scalar(nn)
        self.declare_partials('h', 'r', rows=rows, cols=cols)
        self.declare_partials('v_rel_mag', ['r', 'v'], rows=rows, cols=cols)
        rows, cols = vec_diag(nn)
        self.declare_partials('v_rel', 'v', rows=rows, cols=cols, val=1.0)
        # omega x r = w (-r_y, r_x, 0): v_rel_x += w r_y, v_rel_y -= w r_x
        i3 = 3 * np.arange(nn)
        self.declare_partials('v_rel', 'r', rows=np.concatenate([i3, i3 + 1]),
                              cols=np.concatenate([i3 + 1, i3]),
                              val=np.concatenate([np.full(nn, w), np.full(nn, -w)]))

    def compute(self, inputs, outputs):
        r = inputs['r']
        v_rel = relative_velocity(r, inputs['v'], self.options['omega_earth'])
        outputs['h'] = altitude(r, self.options['altitude'], self.options['earth_radius'], jac=False)[0]
        outputs['v_rel'] = v_rel
        outputs['v_rel_mag'] = vector_norm(v_rel, jac=False)[0]

    def compute_partials(self, inputs, partials):
        r = inputs['r']
        w = rotation_matrix(self.options['omega_earth'])
        v_rel = relative_velocity(r, inputs['v'], self.options['omega_earth'])
        partials['h', 'r'] = altitude(r, self.options['altitude'], self.options['earth_radius'])[1].ravel()
        dvm_dvrel = vector_norm(v_rel)[1]
        partials['v_rel_mag', 'v'] = dvm_dvrel.ravel()
        partials['v_rel_mag', 'r'] = (dvm_dvrel @ w).ravel()
