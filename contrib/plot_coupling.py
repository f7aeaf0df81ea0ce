#!/usr/bin/python3
"""Figure of doc/coupling.md: the seed case with the three coupling modes.
Usage:
  contrib/plot_coupling.py NAME RIGID_DIR ONE_WAY_SOLID_DIR TWO_WAY_DIR
RIGID_DIR is a rigid-substrate fluid run (the fluid folder of a one-way
run will do), ONE_WAY_SOLID_DIR the solid folder of a one-way run,
TWO_WAY_DIR a two-way run. Writes doc/figures/NAME.png: the largest
pressure on the substrate surface and the largest compressive stress
-sigma_zz in the substrate against t*."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIG = os.path.join(ROOT, "doc", "figures")
P_WH = 143e6


def read(folder):
    with open(os.path.join(folder, "time_series.csv")) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main(name, rigid, one_way, two_way):
    r, o, t = read(rigid), read(one_way), read(two_way)
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    ax[0].plot(r["t_star"], [p / P_WH for p in r["max_wall_pressure"]],
               label="rigid (and one-way load)")
    ax[0].plot(t["t_star"], [p / P_WH for p in t["max_interface_pressure"]],
               label="two-way")
    ax[0].set_xlabel("t*")
    ax[0].set_ylabel("max interface pressure p*")
    ax[0].legend(fontsize=8)
    ax[1].plot(o["t_star"], [s / 1e6 for s in o["max_sigma_zz"]], label="one-way")
    ax[1].plot(t["t_star"], [s / 1e6 for s in t["max_sigma_zz"]], label="two-way")
    ax[1].set_xlabel("t*")
    ax[1].set_ylabel("max compressive -sigma_zz [MPa]")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(FIG, exist_ok=True)
    fig.savefig(os.path.join(FIG, name + ".png"), dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    main(*sys.argv[1:])
