"""The DEM's version: written into checkpoints and results, checked on restart."""

__version__ = "0.2.0"  # 0.2: checkpoints hold the 5-byte neighbour list (nb_img), not disp2
