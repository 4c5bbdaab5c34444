"""Drag force vector, thesis Eq. 4.15: D = -1/2 rho S C_D |v_rel| v_rel.

The output `drag` is the force acting on the vehicle (it points against v_rel), as in
the thesis, so the equation of motion adds it: v_dot = g + (T u + D)/m (Eq. 4.2).
`drag_mag` = |D| = q C_D S is the (positive) magnitude used in Eq. 4.38.
C_D enters as an (nn,) input so a C_D(Mach) table component can feed it.
"""
import numpy as np
import openmdao.api as om

from lvmdo.ode._sparsity import scalar_to_vec, vec_diag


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

    def compute(self, inputs, outputs):
        rho, cd, s = inputs['rho'], inputs['cd'], inputs['s_ref']
        vm = inputs['v_rel_mag']
        outputs['drag'] = -(0.5 * rho * cd * s * vm)[:, None] * inputs['v_rel']
        outputs['drag_mag'] = 0.5 * rho * cd * s * vm ** 2

    def compute_partials(self, inputs, partials):
        rho, cd, s = inputs['rho'], inputs['cd'], inputs['s_ref']
        vm = inputs['v_rel_mag']
        v_rel = inputs['v_rel']
        half_vm_vrel = -0.5 * vm[:, None] * v_rel
        partials['drag', 'rho'] = ((cd * s)[:, None] * half_vm_vrel).ravel()
        partials['drag', 'cd'] = ((rho * s)[:, None] * half_vm_vrel).ravel()
        partials['drag', 's_ref'] = ((rho * cd)[:, None] * half_vm_vrel).ravel()
        k = 0.5 * rho * cd * s
        partials['drag', 'v_rel_mag'] = (-k[:, None] * v_rel).ravel()
        partials['drag', 'v_rel'] = np.repeat(-k * vm, 3)
        partials['drag_mag', 'rho'] = 0.5 * cd * s * vm ** 2
        partials['drag_mag', 'cd'] = 0.5 * rho * s * vm ** 2
        partials['drag_mag', 's_ref'] = 0.5 * rho * cd * vm ** 2
        partials['drag_mag', 'v_rel_mag'] = 2.0 * k * vm
