"""The theory: closures (g0, Garzo-Dufty, K, EKT), homogeneous shear and cooling, the plane-shear BVP and its
Johnson-Jackson walls, the LSD contact time, and the range checks. A leaf: imports nothing else of pydriver
or dem, so both the driver and the DEM take their formulas from here."""
