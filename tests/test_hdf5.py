"""timeseries.h5 read back through h5py matches timeseries.csv exactly (tests/test_hdf5.sh).

Every CSV number is parsed with float() (correctly rounded, as strtod) and compared bit for bit
with the HDF5 value; NaN must stand where NaN stands. Also: one dataset per column group, in the
CSV's column order, chunked and compressed, with columns and units attributes.
Usage: /usr/bin/python3 test_hdf5.py RUN_FOLDER"""
import csv
import struct
import sys

import h5py

GROUPS = ["time", "joint", "residuals", "loads", "muscles", "energy", "reactions"]


def bits(x):
    return struct.pack("<d", x)


def main(folder):
    with open(f"{folder}/timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert body, "no CSV rows"
    failures = 0
    with h5py.File(f"{folder}/timeseries.h5", "r") as h:
        assert h.attrs["format"] in (b"elbowsim-timeseries 1", "elbowsim-timeseries 1"), h.attrs["format"]
        names = [g for g in GROUPS if g in h]
        assert names[0] == "time" and "muscles" in names and "reactions" in names, names
        col = 0
        for g in names:
            d = h[g]
            assert d.dtype == "float64", (g, d.dtype)
            assert d.chunks is not None and d.compression == "gzip" and d.shuffle, (g, d.chunks, d.compression)
            assert d.shape[0] == len(body), (g, d.shape, len(body))
            if d.ndim == 1:
                width, cols, units = 1, [header[col]], [d.attrs["units"]]
            else:
                width = d.shape[1]
                cols = [c.decode() if isinstance(c, bytes) else c for c in d.attrs["columns"]]
                units = list(d.attrs["units"])
            assert cols == header[col:col + width], (g, cols, header[col:col + width])
            assert len(units) == width and all(units), (g, units)
            data = d[...]
            for r, row in enumerate(body):
                for k in range(width):
                    v = float(row[col + k])
                    x = float(data[r] if d.ndim == 1 else data[r, k])
                    same = (v != v and x != x) or bits(v) == bits(x)
                    if not same:
                        failures += 1
                        if failures < 10:
                            print(f"FAIL {g} row {r} {header[col + k]}: csv {row[col + k]} h5 {x!r}")
            col += width
        assert col == len(header), (col, len(header))
    n = len(body) * len(header)
    print(f"{n} values: {n - failures} equal bit for bit, {failures} differ")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
