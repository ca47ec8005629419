"""The DEM's version: written into checkpoints and results, checked on restart."""
__version__ = "0.1.0"
