"""dem: a numba discrete-element code for frictionless linear spring-dashpot spheres (the paper's reference)."""
