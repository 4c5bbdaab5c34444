"""lvmdo — conceptual design of multistage launch vehicles on OpenMDAO + Dymos."""

__version__ = "0.1.0"
