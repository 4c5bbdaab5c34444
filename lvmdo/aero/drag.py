"""Drag force vector, thesis Eq. 4.15: D = -1/2 rho S C_D |v_rel| v_rel.

The output `drag` is the force acting on the vehicle (it points against v_rel), as in
the thesis, so the equation of motion adds it: v_dot = g + (T u + D)/m (Eq. 4.2).
`drag_mag` = |D| = q C_D S is the (positive) magnitude used in Eq. 4.38.
C_D enters as an (nn,) input so a C_D(Mach) table component can feed it.
"""
import numpy as np
import openmdao.api as om

from lvmdo.numerics import scalar_to_vec, vec_diag


def drag_force(rho, cd, s_ref, vm, v_rel, jac=True):
    """Drag D = -rho C_D S |v_rel| v_rel / 2 (Eq 4.15), |D| = rho C_D S |v_rel|^2 / 2, for
    (n,) rho, cd, s_ref, |v_rel| and (n, 3) v_rel.

    Returns ``(D, |D|, partials)``; ``partials`` (None if not ``jac``) maps each argument name to
    ``(dD/dx, d|D|/dx)``: (n, 3) and (n,) for the scalars, and for ``v_rel`` the diagonal (n,)
    of dD/dv_rel (= -k |v_rel| I) with d|D|/dv_rel = 0 (|D| depends on v_rel via |v_rel| only).
    """
    k = 0.5 * rho * cd * s_ref
    drag = -np.asarray(k * vm)[..., None] * v_rel
    mag = k * vm ** 2
    if not jac:
        return drag, mag, None
    half_vm_vrel = -0.5 * vm[..., None] * v_rel
    half_vm2 = 0.5 * vm ** 2
    partials = {
        'rho': ((cd * s_ref)[..., None] * half_vm_vrel, cd * s_ref * half_vm2),
        'cd': ((rho * s_ref)[..., None] * half_vm_vrel, rho * s_ref * half_vm2),
        's_ref': ((rho * cd)[..., None] * half_vm_vrel, rho * cd * half_vm2),
        'v_rel_mag': (-k[..., None] * v_rel, 2.0 * k * vm),
        'v_rel': (-k * vm, None),
    }
    return drag, mag, partials


class DragComp(om.ExplicitComponent):

    def initialize(self):
        self.options.declare('num_nodes', types=int)

    def setup(self):
        nn = self.options['num_nodes']
        ar = np.arange(nn)
        self.add_input('rho', shape=(nn,), units='kg/m**3', desc='air density')
        self.add_input('v_rel', shape=(nn, 3), units='m/s', desc='air-relative velocity')
        self.add_input('v_rel_mag', shape=(nn,), units='m/s', desc='air-relative speed')
        self.add_input('cd', shape=(nn,), units=None, desc='drag coefficient')
        self.add_input('s_ref', shape=(nn,), units='m**2', desc='aerodynamic reference area')
        self.add_output('drag', shape=(nn, 3), units='N', desc='drag force vector')
        self.add_output('drag_mag', shape=(nn,), units='N', desc='drag force magnitude')

        rows, cols = scalar_to_vec(nn)
        self.declare_partials('drag', ['rho', 'cd', 's_ref', 'v_rel_mag'], rows=rows, cols=cols)
        rows, cols = vec_diag(nn)
        self.declare_partials('drag', 'v_rel', rows=rows, cols=cols)
        self.declare_partials('drag_mag', ['rho', 'cd', 's_ref', 'v_rel_mag'], rows=ar, cols=ar)

    def _eval(self, inputs, jac):
        return drag_force(inputs['rho'], inputs['cd'], inputs['s_ref'], inputs['v_rel_mag'], inputs['v_rel'], jac)

    def compute(self, inputs, outputs):
        outputs['drag'], outputs['drag_mag'], _ = self._eval(inputs, False)

    def compute_partials(self, inputs, partials):
        d = self._eval(inputs, True)[2]
        for name in ('rho', 'cd', 's_ref', 'v_rel_mag'):
            partials['drag', name] = d[name][0].ravel()
            partials['drag_mag', name] = d[name][1]
        partials['drag', 'v_rel'] = np.repeat(d['v_rel'][0], 3)
