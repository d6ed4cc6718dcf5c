"""The plotting dependencies, or exit code 3 (cosim reports the plots as skipped)."""
import sys

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:  # cosim says which interpreters lacked them
    sys.exit(3)


def require_h5py():
    """h5py, for the modules that read HDF5 time histories; exit 3 without it."""
    try:
        import h5py
    except ImportError:
        sys.exit(3)
    return h5py


def text(attrs, name, default=""):
    """An HDF5 string attribute as str (h5py gives bytes or str)."""
    value = attrs.get(name, default)
    return value.decode() if isinstance(value, bytes) else str(value)


__all__ = ["np", "plt", "matplotlib", "require_h5py", "text"]
