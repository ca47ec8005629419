"""The OpenFOAM path: environment, scenes and their parameters, case writing, running granularFoam, reading
fields back with meshio, and the `pydriver run` command."""
