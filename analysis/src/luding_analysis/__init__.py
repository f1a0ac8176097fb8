"""Analysis of isotropic-compression runs made with the luding LAMMPS plugin."""

__version__ = "0.1.0"
