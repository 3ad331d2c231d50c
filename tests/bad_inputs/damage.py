#!/usr/bin/python3
"""Copies a granwave checkpoint and damages one dataset, as a disk error or another code might:
damage.py IN.h5 OUT.h5 KIND (the kinds are listed in DAMAGES)."""
import shutil
import sys

import h5py
import numpy as np


def replace(f, path, values):
    unit = f[path].attrs.get("unit", "1")
    dtype = f[path].dtype
    del f[path]
    f.create_dataset(path, data=np.asarray(values, dtype=dtype))
    f[path].attrs["unit"] = unit


def set_item(path, index, value):
    def apply(f):
        data = f[path][()]
        data[index] = value
        replace(f, path, data)
    return apply


def zero_particles(f):
    for name in ("position", "velocity", "angular_velocity", "force", "torque"):
        replace(f, "/particles/" + name, np.zeros((0, 3)))
    for name in ("radius", "mass", "inertia", "motion", "id"):
        replace(f, "/particles/" + name, np.zeros((0,)))
    for name in list(f["/contacts"].keys()):
        shape = f["/contacts/" + name].shape
        replace(f, "/contacts/" + name, np.zeros((0,) + shape[1:]))
    replace(f, "/neighbors/reference_position", np.zeros((0, 3)))
    replace(f, "/neighbors/offset", np.zeros((1,)))
    replace(f, "/neighbors/contact_of", np.zeros((0,)))


def thin_cell(f):
    h = f["/cell/h"][()]
    h[2, 2] = 0.2 * 2.0 * f["/particles/radius"][()].max()  # 5 times thinner than a diameter
    replace(f, "/cell/h", h)


DAMAGES = {
    "offset": set_item("/neighbors/offset", 3, 1 << 30),
    "offset_decreasing": set_item("/neighbors/offset", 5, 0),
    "contact_of": set_item("/neighbors/contact_of", 0, -7),
    "contact_j": set_item("/contacts/j", 0, 1000000),
    "shift": set_item("/contacts/shift", (0, 1), 1 << 30),
    "cell_zero": lambda f: replace(f, "/cell/h", np.zeros((3, 3))),
    "cell_nan": set_item("/cell/h", (1, 1), np.nan),
    "cell_thin": thin_cell,
    "zero_particles": zero_particles,
    "radius_negative": set_item("/particles/radius", 4, -2.0e-5),
    "mass_zero": set_item("/particles/mass", 2, 0.0),
    "velocity_huge": set_item("/particles/velocity", (6, 0), 1.0e200),
    "position_nan": set_item("/particles/position", (1, 2), np.nan),
    "fingerprint_other": lambda f: f.attrs.__setitem__("scene_fingerprint", "0123456789abcdef"),
}

if __name__ == "__main__":
    source, target, kind = sys.argv[1:4]
    shutil.copyfile(source, target)
    with h5py.File(target, "r+") as f:
        DAMAGES[kind](f)
