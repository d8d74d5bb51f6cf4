"""A reader of OpenSim Storage (.sto) and Motion (.mot) files, written from OpenSim's
documented format ("Storage (.sto) Files" and "Motion (.mot) Files" in OpenSim's
documentation), independent of elbowsim's writer:

    <name>                 the first line: the name the file is known by in OpenSim
    version=1              (since OpenSim 2.3.2)
    nRows=<rows>           data rows
    nColumns=<columns>     data columns, the time column included
    inDegrees=yes|no       angles in degrees or radians (old files: radians)
    endheader
    <labels>               tab-separated column labels; for .sto the first is "time"
    <rows>                 whitespace-separated numbers, nRows of them

read_storage(path) returns (header dict, labels list, rows list of float lists) and raises
ValueError on any departure from the format."""
import math


def read_storage(path, require_time_first=True):
    with open(path, "r", encoding="ascii") as f:
        lines = f.read().split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    if not lines:
        raise ValueError(f"{path}: empty")
    header = {"name": lines[0]}
    i = 1
    while i < len(lines) and lines[i].strip() != "endheader":
        line = lines[i]
        if "=" in line:
            k, v = line.split("=", 1)
            header[k.strip()] = v.strip()
        i += 1
    if i == len(lines):
        raise ValueError(f"{path}: no endheader line")
    i += 1
    for key in ("version", "nRows", "nColumns", "inDegrees"):
        if key not in header:
            raise ValueError(f"{path}: header lacks {key}=")
    if header["version"] != "1":
        raise ValueError(f"{path}: version={header['version']}, expected 1")
    if header["inDegrees"] not in ("yes", "no"):
        raise ValueError(f"{path}: inDegrees={header['inDegrees']}, expected yes or no")
    nrows, ncols = int(header["nRows"]), int(header["nColumns"])
    if i >= len(lines):
        raise ValueError(f"{path}: no column labels")
    labels = lines[i].split("\t")
    i += 1
    if len(labels) != ncols:
        raise ValueError(f"{path}: {len(labels)} labels, nColumns={ncols}")
    if require_time_first and labels[0] != "time":
        raise ValueError(f"{path}: the first column is '{labels[0]}', not time")
    if len(set(labels)) != len(labels):
        raise ValueError(f"{path}: repeated column labels")
    rows = []
    for r, line in enumerate(lines[i:]):
        fields = line.split()
        if len(fields) != ncols:
            raise ValueError(f"{path}: data row {r + 1}: {len(fields)} values, nColumns={ncols}")
        rows.append([float(x) for x in fields])
    if len(rows) != nrows:
        raise ValueError(f"{path}: {len(rows)} data rows, nRows={nrows}")
    t = [row[0] for row in rows]
    if require_time_first and any(not (b >= a) for a, b in zip(t, t[1:])):
        raise ValueError(f"{path}: time does not increase")
    return header, labels, rows


if __name__ == "__main__":
    import sys
    h, labels, rows = read_storage(sys.argv[1])
    print(h, len(labels), len(rows), not any(math.isnan(x) for r in rows for x in r))
