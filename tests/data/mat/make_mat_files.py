#!/usr/bin/python3
"""Writes the .mat twins of recording.csv (README.md of tests/data): MATLAB v5 files with
scipy.io.savemat, and a v7.3 (HDF5) file with h5py in MATLAB's own layout."""
import csv
import os

import h5py
import numpy as np
import scipy.io

here = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(here, "recording.csv")) as f:
    rows = list(csv.reader(f))
header, data = rows[0], np.array(rows[1:], dtype=float)
columns = {name: data[:, i] for i, name in enumerate(header)}

scipy.io.savemat(os.path.join(here, "recording_v5.mat"), columns, oned_as="column")
scipy.io.savemat(os.path.join(here, "recording_struct.mat"), {"rec": columns}, oned_as="column")
scipy.io.savemat(os.path.join(here, "recording_matrix.mat"), {"data": data, "subject": "M1"})

# MATLAB v7.3: an HDF5 file with a 512-byte user block holding the MAT header (116 bytes of
# text, 8 of subsystem offset, version 0x0200, endian indicator 'IM'); each variable a dataset
# whose HDF5 shape is MATLAB's reversed (an n x 1 column is (1, n)), with its MATLAB_class
# attribute.
path = os.path.join(here, "recording_v73.mat")
with h5py.File(path, "w", userblock_size=512, libver="earliest") as f:
    for name, v in columns.items():
        d = f.create_dataset(name, data=v.reshape(1, -1))
        # A fixed-length string of the class name, as MATLAB writes it: null-terminated type,
        # its bytes written as they are (h5py's conversion from a null-padded numpy string
        # would end it early: "doubl").
        string = h5py.h5t.C_S1.copy()
        string.set_size(len("double"))
        string.set_strpad(h5py.h5t.STR_NULLTERM)
        attr = h5py.h5a.create(d.id, b"MATLAB_class", string, h5py.h5s.create(h5py.h5s.SCALAR))
        attr.write(np.array(b"double", dtype="S6"), mtype=string)
text = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: wristlab tests HDF5 schema 1.00 ."
header73 = text.ljust(116, b" ") + b"\0" * 8 + b"\x00\x02" + b"IM"
with open(path, "r+b") as f:
    f.write(header73.ljust(512, b"\0"))

# Files the reader refuses, each for one reason (mat_file_test.cpp).
t = np.linspace(0.0, 0.1, 11)
struct_array = np.empty((1, 2), dtype=[("time", "O")])
struct_array[0, 0]["time"] = t
struct_array[0, 1]["time"] = t
bad = {
    "bad_complex.mat": {"time": t, "alpha": t + 1j * t},
    "bad_length.mat": {"time": t, "alpha": t[:10]},
    "bad_nan.mat": {"time": t, "alpha": np.where(t > 0.05, np.nan, t)},
    "bad_logical.mat": {"time": t, "alpha": t > 0.05},
    "bad_cell.mat": {"time": t, "alpha": np.array([t, "x"], dtype=object)},
    "bad_struct_array.mat": {"rec": struct_array},
    "bad_3d.mat": {"time": t, "alpha": np.zeros((11, 2, 2))},
}
for name, variables in bad.items():
    scipy.io.savemat(os.path.join(here, name), variables, oned_as="column")
