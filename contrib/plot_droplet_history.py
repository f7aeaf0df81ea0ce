#!/usr/bin/python3
"""Figure of doc/coupling.md: the histories of two-way runs of the seed case.
Usage:
  contrib/plot_droplet_history.py NAME LABEL=RUN_DIR [LABEL=RUN_DIR ...]
Each RUN_DIR is the output folder of a two-way run. Writes
doc/figures/NAME.png with three panels against t*: the largest pressure on
the substrate surface (p* = p / (rho_l c_l V0)), the largest compressive
stress -sigma_zz in the substrate, and the FGMRES iterations per Newton
iteration of each step. Prints, per run, the steps, the Newton and FGMRES
iterations (mean and largest per Newton iteration) and the peaks."""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_coupling import FIG, P_WH, read  # noqa: E402


def main(name, runs):
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    for label, folder in runs:
        s = read(folder)
        # The first row is the initial state, before any step.
        steps = range(1, len(s["step"]))
        t = [s["t_star"][i] for i in steps]
        per_newton = [s["linear_iterations"][i] / s["newton_iterations"][i]
                      for i in steps]
        p = [x / P_WH for x in s["max_interface_pressure"]]
        sz = [x / 1e6 for x in s["max_sigma_zz"]]
        ax[0].plot(s["t_star"], p, label=label)
        ax[1].plot(s["t_star"], sz, label=label)
        ax[2].plot(t, per_newton, ".", ms=3, label=label)
        newton = sum(s["newton_iterations"][i] for i in steps)
        linear = sum(s["linear_iterations"][i] for i in steps)
        k = max(range(len(p)), key=lambda i: p[i])
        j = max(range(len(sz)), key=lambda i: sz[i])
        print(f"{label}: {len(steps)} steps to t* = {s['t_star'][-1]:.4f}, "
              f"DoFs {int(min(s['n_dofs']))}-{int(max(s['n_dofs']))}, "
              f"Newton {int(newton)} (at most "
              f"{int(max(s['newton_iterations'][i] for i in steps))}), "
              f"FGMRES {int(linear)} ({linear / newton:.1f} per Newton "
              f"iteration, at most {max(per_newton):.1f} in a step); "
              f"largest p* {p[k]:.4f} at t* = {s['t_star'][k]:.4f}, "
              f"-sigma_zz {sz[j]:.2f} MPa at t* = {s['t_star'][j]:.4f}, "
              f"|u| {max(s['max_interface_displacement']) * 1e9:.1f} nm, "
              f"von Mises {max(s['max_von_mises']) / 1e6:.2f} MPa, "
              f"min det F {min(s['min_mesh_jacobian']):.5f}")
    ax[0].set_ylabel("max interface pressure p*")
    ax[1].set_ylabel("max compressive -sigma_zz [MPa]")
    ax[2].set_ylabel("FGMRES iterations per Newton iteration")
    for a in ax:
        a.set_xlabel("t*")
        a.legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(FIG, exist_ok=True)
    fig.savefig(os.path.join(FIG, name + ".png"), dpi=110)


if __name__ == "__main__":
    if len(sys.argv) < 3 or any("=" not in a for a in sys.argv[2:]):
        sys.exit(__doc__)
    main(sys.argv[1], [tuple(a.split("=", 1)) for a in sys.argv[2:]])
