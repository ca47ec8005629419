"""Studies over many runs: resumable sweeps and their backends (theory, DEM, OpenFOAM), the stability matrix,
comparisons with the DEM, and the paper's reproduction."""
