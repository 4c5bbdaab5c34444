"""lvmdo — conceptual design of multistage launch vehicles on OpenMDAO + Dymos."""

from lvmdo._version import __version__

__all__ = ["__version__"]
