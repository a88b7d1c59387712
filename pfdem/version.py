"""pfdem's version, stored in every run file and checkpoint (a module of its own, at the bottom
of the layers, so that the run files' writers need not import the package's face)."""

__version__ = "0.1.0"
