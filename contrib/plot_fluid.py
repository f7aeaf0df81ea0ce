#!/usr/bin/python3
"""Figures of doc/fluid-validation.md from the output folders of the fluid
runs. Usage:
  contrib/plot_fluid.py droplet DIR     # prm/droplet_impact_rigid.prm output
  contrib/plot_fluid.py bubble DIR [LABEL DIR2 LABEL2 ...]
                                        # prm/rising_bubble.prm output
  contrib/plot_fluid.py resolution DIR1 LABEL1 DIR2 LABEL2 ...
                                        # wall pressure of several droplet runs
Writes PNG files into doc/figures/."""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIG = os.path.join(ROOT, "doc", "figures")


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def droplet(folder, name="droplet_rigid"):
    ts = read(os.path.join(folder, "time_series.csv"))
    p_wh, R, V0 = 143e6, 250e-6, 100.0
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    ax[0].plot(ts["t_star"], [p / p_wh for p in ts["max_wall_pressure"]])
    ax[0].set_xlabel("t*")
    ax[0].set_ylabel("max wall pressure p*")
    ax[0].axhline(0.714, ls="--", c="gray", lw=0.8)
    ax[0].text(ts["t_star"][0], 0.73, "seed, t* = 0: 0.714", fontsize=8)
    ax[1].plot(ts["t_star"], [r / R for r in ts["wetted_radius"]], label="wetted r*")
    ax[1].plot(ts["t_star"], [v / V0 / 10 for v in ts["max_radial_velocity"]],
               label="max V_r* / 10")
    ax[1].set_xlabel("t*")
    ax[1].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(FIG, name + "_history.png"), dpi=120)

    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    for path in sorted(glob.glob(os.path.join(folder, "profile_wall_*.csv"))):
        t = os.path.basename(path)[len("profile_wall_"):-4]
        pr = read(path)
        ax[0].plot(pr["r_star"], pr["p_star"], label=f"t* = {float(t):g}")
        ax[1].plot(pr["r_star"], pr["V_r_star"], label=f"t* = {float(t):g}")
    ax[0].set_xlim(0, 1.5)
    ax[1].set_xlim(0, 1.5)
    ax[0].set_xlabel("r*")
    ax[1].set_xlabel("r*")
    ax[0].set_ylabel("p* at the wall line")
    ax[1].set_ylabel("V_r* at the wall line")
    ax[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(FIG, name + "_profiles.png"), dpi=120)


def bubble(*args):
    """One folder, or pairs FOLDER LABEL: rise velocity, circularity and
    centroid against Hysing's reference values (dashed)."""
    pairs = [(args[0], None)] if len(args) == 1 else list(zip(args[::2], args[1::2]))
    fig, ax = plt.subplots(1, 3, figsize=(12, 3.5))
    for folder, label in pairs:
        ts = read(os.path.join(folder, "time_series.csv"))
        ax[0].plot(ts["time"], ts["phase_velocity_y"], label=label)
        ax[1].plot(ts["time"], ts["circularity"], label=label)
        ax[2].plot(ts["time"], ts["centroid_y"], label=label)
    for a, ref, name in zip(ax, (0.2417, 0.9013, 1.0813),
                            ("rise velocity", "circularity", "centroid y")):
        a.axhline(ref, ls="--", c="gray", lw=0.8)
        a.set_ylabel(name)
        a.set_xlabel("t")
    if pairs[0][1] is not None:
        ax[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(FIG, "rising_bubble.png"), dpi=120)


def resolution(*args):
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for folder, label in zip(args[0::2], args[1::2]):
        ts = read(os.path.join(folder, "time_series.csv"))
        ax.plot(ts["t_star"], [p / 143e6 for p in ts["max_wall_pressure"]],
                label=label)
    ax.set_xlabel("t*")
    ax.set_ylabel("max wall pressure p*")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(FIG, "droplet_rigid_resolution.png"), dpi=120)


if __name__ == "__main__":
    os.makedirs(FIG, exist_ok=True)
    if sys.argv[1] == "resolution":
        resolution(*sys.argv[2:])
    else:
        {"droplet": droplet, "bubble": bubble}[sys.argv[1]](*sys.argv[2:])
