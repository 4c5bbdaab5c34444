"""Mass disciplines: upper-stage propellant budget (:mod:`~lvmdo.mass.budget`, thesis Sec. 4.1.1.2),
separation masses (:mod:`~lvmdo.mass.separation`), stage sizing models (:mod:`~lvmdo.mass.sizing`, numpy)
and their components (:mod:`~lvmdo.mass.sizing_comp`), the phases' mass bookkeeping
(:mod:`~lvmdo.mass.phase_terms`). Nothing is imported here (the sizing models load without OpenMDAO)."""
