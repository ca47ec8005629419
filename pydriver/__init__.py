"""pydriver: kinetic theory (KT/MKT/EKT) of dense granular shear flow, the OpenFOAM driver, the paper's comparisons."""

__version__ = "0.1.0"
