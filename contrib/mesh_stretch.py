#!/usr/bin/python3
"""How the fluid mesh carries a moving solid: det F of the mesh motion.

Usage: contrib/mesh_stretch.py figure.png label=run.pvtu [label=run.pvtu ...]
       [--box xmin,xmax,ymin,ymax]

Reads the deformed output of impinge (the VTU pieces a .pvtu names, in
deal.II's zlib-compressed binary form) and draws, for each run side by side,
the output cells on the deformed configuration coloured by the ratio of
their deformed to their reference area (the cell's det F of the mesh motion,
reference = points - displacement). Prints, per run, the smallest and the
largest ratio and where they are. The default box is the Turek-Hron beam's
tip region. doc/coupling.md (FSI2) shows what it found.
"""
import base64
import os
import re
import struct
import sys
import zlib

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import PolyCollection

TYPES = {"Float32": np.float32, "Float64": np.float64, "Int32": np.int32,
         "Int64": np.int64, "UInt8": np.uint8}


def decode(text, dtype):
    """One zlib-compressed binary DataArray: a base64 header of four
    uint32 (one block: count, block size, last size, compressed size), then
    the base64 of the compressed block."""
    text = text.strip()
    header = base64.b64decode(text[:24])
    blocks = struct.unpack("<I", header[:4])[0]
    if blocks != 1:
        sys.exit("mesh_stretch.py: only single-block arrays are read")
    return np.frombuffer(zlib.decompress(base64.b64decode(text[24:])),
                         dtype=dtype)


def read_piece(path):
    text = open(path).read()
    arrays = {}
    for m in re.finditer(r"<DataArray([^>]*)>([^<]*)</DataArray>", text):
        attributes, data = m.groups()
        name = re.search(r'Name="([^"]*)"', attributes)
        name = name.group(1) if name else "points"
        kind = re.search(r'type="([^"]*)"', attributes).group(1)
        width = re.search(r'NumberOfComponents="([^"]*)"', attributes)
        values = decode(data, TYPES[kind])
        if width and int(width.group(1)) > 1:
            values = values.reshape(-1, int(width.group(1)))
        arrays.setdefault(name, values)
    return arrays


def read_run(pvtu):
    folder = os.path.dirname(pvtu)
    pieces = re.findall(r'<Piece Source="([^"]*)"', open(pvtu).read())
    points, cells, offset = [], [], 0
    for piece in pieces:
        a = read_piece(os.path.join(folder, piece))
        x = a["points"][:, :2]
        points.append(np.hstack([x, x - a["displacement"][:, :2]]))
        cells.append(a["connectivity"].reshape(-1, 4) + offset)
        offset += len(x)
    return np.vstack(points), np.vstack(cells)


def signed_area(q):
    x, y = q[:, :, 0], q[:, :, 1]
    return 0.5 * np.sum(x * np.roll(y, -1, 1) - np.roll(x, -1, 1) * y, 1)


def main(argv):
    box = (0.45, 0.8, 0.0, 0.41)
    if "--box" in argv:
        i = argv.index("--box")
        box = tuple(float(v) for v in argv[i + 1].split(","))
        del argv[i:i + 2]
    if len(argv) < 2:
        sys.exit(__doc__)
    figure, runs = argv[0], [a.rsplit("=", 1) for a in argv[1:]]
    fig, axes = plt.subplots(1, len(runs), figsize=(6 * len(runs), 6),
                             squeeze=False)
    for ax, (label, pvtu) in zip(axes[0], runs):
        points, cells = read_run(pvtu)
        deformed = points[cells][:, :, :2]
        ratio = signed_area(deformed) / signed_area(points[cells][:, :, 2:])
        lo, hi = np.argmin(ratio), np.argmax(ratio)
        print(f"{label}: det F from {ratio[lo]:.3f} at "
              f"({deformed[lo, :, 0].mean():.4f}, "
              f"{deformed[lo, :, 1].mean():.4f}) to {ratio[hi]:.3f} at "
              f"({deformed[hi, :, 0].mean():.4f}, "
              f"{deformed[hi, :, 1].mean():.4f})")
        shown = PolyCollection(deformed, array=ratio, cmap="coolwarm",
                               edgecolors="k", linewidths=0.1)
        shown.set_clim(0., 5.5)
        ax.add_collection(shown)
        ax.set_xlim(box[0], box[1])
        ax.set_ylim(box[2], box[3])
        ax.set_aspect("equal")
        ax.set_title(f"{label}: det F {ratio[lo]:.2f} to {ratio[hi]:.2f}")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        fig.colorbar(shown, ax=ax, shrink=0.8, label="det F of the mesh")
    fig.savefig(figure, dpi=110, bbox_inches="tight")
    print(f"wrote {figure}")


if __name__ == "__main__":
    main(sys.argv[1:])
