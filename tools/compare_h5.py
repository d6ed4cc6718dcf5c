#!/usr/bin/env python3
"""Bit-for-bit comparison of two sets of cosim HDF5 outputs.

Usage: compare_h5.py DIR_A DIR_B

Every dataset of every .h5 file in DIR_A (time histories and field snapshots) must
exist in the same file of DIR_B with the same shape and the same bits. Prints one line
per file and exits 1 on any difference (naming the file and dataset).
"""
import os
import sys

try:
    import h5py
    import numpy as np
except ImportError as exc:
    sys.exit(f"compare_h5.py: {exc} (use /usr/bin/python3)")


def datasets(group):
    names = []
    group.visititems(lambda name, obj: names.append(name) if isinstance(obj, h5py.Dataset) else None)
    return names


def main(a, b):
    differences = 0
    files = sorted(f for f in os.listdir(a) if f.endswith(".h5"))
    if not files:
        sys.exit(f"compare_h5.py: no .h5 files in {a}")
    for name in files:
        with h5py.File(os.path.join(a, name), "r") as fa, h5py.File(os.path.join(b, name), "r") as fb:
            names = datasets(fa)
            bad = [n for n in names if n not in fb or fa[n].shape != fb[n].shape
                   or not np.array_equal(fa[n][()], fb[n][()])]
            for n in bad:
                print(f"DIFF {name}: {n}")
            differences += len(bad)
            print(f"{name}: {len(names)} datasets, {'identical' if not bad else f'{len(bad)} differ'}")
    print("all identical" if differences == 0 else f"{differences} datasets differ")
    return 1 if differences else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
