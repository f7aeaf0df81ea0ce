#!/usr/bin/python3
"""Periodic state of Turek-Hron FSI2 from a run of prm/turek_hron_fsi2.prm.

Usage: contrib/turek_hron_fsi2.py [output folder] [start time] [figure]
The output folder defaults to output/turek_hron_fsi2, the start of the
analysed window to the last four beam periods of the run, the figure to
doc/figures/turek_hron_fsi2.png (a name without a folder goes there).

Over the window it prints, for u_y(A) (points.csv) and the drag
(fluid_force_x of time_series.csv), mean = (max + min)/2, amplitude =
(max - min)/2 and the frequency from the mean-crossings, the way Turek and
Hron (2006) report them, beside their values; then the same period by
period (u_y(A) between its upward zero crossings, the drag over the same
times), which shows whether the state has settled; and writes the figure.
"""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
folder = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
    root, "output", "turek_hron_fsi2")

REFERENCE = {"u_y(A) [m]": (1.23e-3, 8.06e-2, 2.0),
             "drag [N/m]": (208.83, 73.75, 3.8)}


def columns(path):
    with open(path) as f:
        rows = [r for r in csv.DictReader(f)]
    return {k: [float(r[k]) for r in rows] for k in rows[0] if k}


def crossings(t, y, level):
    """Times where y crosses level upwards, linearly interpolated."""
    out = []
    for k in range(1, len(y)):
        if y[k - 1] < level <= y[k]:
            s = (level - y[k - 1]) / (y[k] - y[k - 1])
            out.append(t[k - 1] + s * (t[k] - t[k - 1]))
    return out


def periodic_state(t, y, start):
    window = [(a, b) for a, b in zip(t, y) if a >= start]
    tw, yw = [a for a, _ in window], [b for _, b in window]
    hi, lo = max(yw), min(yw)
    mean, amplitude = 0.5 * (hi + lo), 0.5 * (hi - lo)
    up = crossings(tw, yw, mean)
    frequency = (len(up) - 1) / (up[-1] - up[0]) if len(up) > 1 else 0.
    return mean, amplitude, frequency


points = columns(os.path.join(folder, "points.csv"))
series = columns(os.path.join(folder, "time_series.csv"))
signals = {"u_y(A) [m]": (points["time"], points["u_y_1"]),
           "drag [N/m]": (series["time"], series["fluid_force_x"])}

t_uy, uy = signals["u_y(A) [m]"]
if len(sys.argv) > 2:
    start = float(sys.argv[2])
else:
    # The last four periods of u_y(A), from its mean-crossings.
    up = crossings(t_uy, uy, 0.5 * (max(uy) + min(uy)))
    start = up[-5] if len(up) >= 5 else t_uy[len(t_uy) // 2]
print("window: t = %.3f to %.3f s" % (start, t_uy[-1]))

print("period by period (from upward zero crossings of u_y(A)):")
print("  t_start [s]  u_y amplitude [m]  (vs ref)   drag mean [N/m]  (vs ref)"
      "   drag amplitude [N/m]  (vs ref)")
up0 = crossings(t_uy, uy, 0.)
t_drag, drag = signals["drag [N/m]"]
for a, b in zip(up0[:-1], up0[1:]):
    u = [y for t, y in zip(t_uy, uy) if a <= t < b]
    d = [y for t, y in zip(t_drag, drag) if a <= t < b]
    ua = 0.5 * (max(u) - min(u))
    dm, da = 0.5 * (max(d) + min(d)), 0.5 * (max(d) - min(d))
    print("  %10.3f  %17.4e  (%+5.1f %%)  %15.2f  (%+5.1f %%)  %20.2f  (%+5.1f %%)"
          % (a, ua, 100. * (ua / 8.06e-2 - 1.), dm, 100. * (dm / 208.83 - 1.),
             da, 100. * (da / 73.75 - 1.)))

fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
for ax, (name, (t, y)) in zip(axes, signals.items()):
    mean, amplitude, frequency = periodic_state(t, y, start)
    m0, a0, f0 = REFERENCE[name]
    print("%-11s mean %+.4e (ref %+.4e), amplitude %.4e (ref %.4e, %+.2f %%),"
          " frequency %.3f Hz (ref %.1f, %+.2f %%)"
          % (name, mean, m0, amplitude, a0, 100. * (amplitude / a0 - 1.),
             frequency, f0, 100. * (frequency / f0 - 1.)))
    ax.plot(t, y, lw=0.8)
    ax.axvline(start, color="0.6", ls=":")
    for level in (m0 - a0, m0 + a0):
        ax.axhline(level, color="k", ls="--", lw=0.6)
    ax.set_ylabel(name)
axes[-1].set_xlabel("t [s]")
axes[0].set_title("Turek-Hron FSI2 (dashed: reference mean +- amplitude)")
fig.tight_layout()
figure = sys.argv[3] if len(sys.argv) > 3 else "turek_hron_fsi2.png"
if not os.path.dirname(figure):
    figure = os.path.join(root, "doc", "figures", figure)
os.makedirs(os.path.dirname(figure), exist_ok=True)
fig.savefig(figure, dpi=120)
