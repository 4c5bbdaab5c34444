"""The lvmdo version (one place: the package root and the coloring cache read it without importing each other)."""

__version__ = "0.1.0"
