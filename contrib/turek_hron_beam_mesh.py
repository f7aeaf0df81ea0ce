#!/usr/bin/env python3
"""Structured quad mesh of the Turek-Hron elastic beam (CSM/FSI benchmarks).

The beam occupies y in [0.19, 0.21] between the rigid cylinder (centre
(0.2, 0.2), radius 0.05) and x = 0.6. Its left end follows the cylinder
arc, x = 0.2 + sqrt(0.05^2 - (y - 0.2)^2), at the vertices (the code maps
with Q1, so the arc is resolved by the vertex spacing across the thickness);
--straight puts it on the straight segment x = 0.2 + sqrt(0.05^2 - 0.01^2)
instead. The vertices of a column are spread linearly between the left end
and x = 0.6, so every vertical grid line is straight except the first.

Written as gmsh ASCII 2.2 (as tests/mesh_file.msh), read by deal.II's
GridIn::read_msh: physical surface 1 (solid) on every quad and physical
lines (boundary ids)
  1  clamped end on the cylinder (list under Fixed),
  2  top and bottom faces y = 0.21, y = 0.19 (free),
  3  free end x = 0.6 (free).
Point A = (0.6, 0.2) is a vertex when ny is even.

Cells generated here are used with Initial global refinements = 0 to keep
the arc at every level; global refinement of a coarse file places the new
left-end vertices on the chords.

usage: turek_hron_beam_mesh.py [--nx N] [--ny M] [--straight] out.msh
"""

import argparse
import math

XC, YC, R = 0.2, 0.2, 0.05
Y0, Y1, XR = 0.19, 0.21, 0.6

ID_SOLID = 1
ID_CLAMP, ID_SIDES, ID_END = 1, 2, 3


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=16,
                    help="cells along the beam (default 16)")
    ap.add_argument("--ny", type=int, default=2,
                    help="cells across the thickness, even (default 2)")
    ap.add_argument("--straight", action="store_true",
                    help="straight left end x = 0.2 + sqrt(R^2 - 0.01^2)")
    ap.add_argument("output")
    a = ap.parse_args()
    if a.nx < 1 or a.ny < 1:
        ap.error("--nx and --ny must be positive")
    if a.ny % 2:
        print("warning: odd --ny, point A (0.6, 0.2) is not a vertex")

    def x_left(y):
        dy = (Y1 - YC) if a.straight else (y - YC)
        return XC + math.sqrt(R * R - dy * dy)

    def node(i, j):  # 1-based gmsh node number
        return j * (a.nx + 1) + i + 1

    nodes = []
    for j in range(a.ny + 1):
        y = Y0 + (Y1 - Y0) * j / a.ny
        x0 = x_left(y)
        for i in range(a.nx + 1):
            nodes.append((x0 + (XR - x0) * i / a.nx, y))

    elements = []  # (type, physical tag, node list)
    for j in range(a.ny):  # clamped end, x = x_left(y)
        elements.append((1, ID_CLAMP, [node(0, j + 1), node(0, j)]))
    for i in range(a.nx):  # bottom and top
        elements.append((1, ID_SIDES, [node(i, 0), node(i + 1, 0)]))
        elements.append((1, ID_SIDES, [node(i + 1, a.ny), node(i, a.ny)]))
    for j in range(a.ny):  # free end x = 0.6
        elements.append((1, ID_END, [node(a.nx, j), node(a.nx, j + 1)]))
    for j in range(a.ny):  # quads, counter-clockwise
        for i in range(a.nx):
            elements.append((3, ID_SOLID, [node(i, j), node(i + 1, j),
                                           node(i + 1, j + 1),
                                           node(i, j + 1)]))

    with open(a.output, "w") as f:
        f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n")
        f.write("$Nodes\n%d\n" % len(nodes))
        for k, (x, y) in enumerate(nodes, 1):
            f.write("%d %.15g %.15g 0\n" % (k, x, y))
        f.write("$EndNodes\n$Elements\n%d\n" % len(elements))
        for k, (t, tag, nl) in enumerate(elements, 1):
            f.write("%d %d 2 %d %d %s\n"
                    % (k, t, tag, tag, " ".join(map(str, nl))))
        f.write("$EndElements\n")
    print("%s: %d x %d quads, %d nodes%s" % (
        a.output, a.nx, a.ny, len(nodes),
        " (straight end)" if a.straight else ""))


if __name__ == "__main__":
    main()
