#!/usr/bin/python3
"""The sessile drop of prm/sessile_drop.prm against its static solution.

Usage: contrib/sessile_drop.py [--angle DEG] [--reference FOLDER]
                                [output folder] [figure]
The output folder defaults to output_sessile_drop (where the case file
writes from the project root), the figure to doc/figures/sessile_drop.png;
--angle is the case's Fluid/Contact angle (default 90; 60 for
prm/sessile_drop_wetting.prm). --reference names the output of a run
started from the exact spherical cap of that angle and the same volume, on
the same mesh and interface thickness (its first row suffices).

The static solution is the Young-Laplace shape of the drop's volume under
gravity with the contact angle theta: the curvature
d(psi)/ds + sin(psi)/r = 2/b + (rho_l - rho_g) g z / sigma, z measured down
from the apex, integrated in arc length s from the apex (RK4) to
psi = theta, with the apex radius b found by bisection so that the volume
is the hemisphere's (the runs start from the hemisphere). Its load on the
substrate is the weight of the fluid.
The script uses only the standard library and matplotlib.

From the run's time_series.csv the script prints, beside the static
solution: the load (interface_force_y), the drop of the liquid's centroid
from its value at t = 0 (the diffuse profile shifts the centroid of phi
from the sharp shape's by a nearly constant amount, so the shift is
compared, and so is the wetted radius's change), the fluid's kinetic
energy and its largest radial speed; last, the apparent contact angle,
that of the static shape with the run's final centroid. With --reference
the profile's shift of the centroid is taken from the exact cap at t = 0
(its centroid against the sharp cap's) instead of from the hemisphere, and
a second reading comes from the load: a drop at rest at theta_app loads
the substrate with its weight plus 2 pi a sigma (sin theta_app - sin
theta), the pull of the prescribed angle (fluid.md) against the
interface's own.
"""
import csv
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

# prm/sessile_drop.prm
R = 1e-3            # drop radius [m] (hemisphere)
RHO_L, RHO_G = 1000.0, 1.0  # [kg/m^3]
SIGMA = 0.07        # [N/m]
G = 10.0            # [m/s^2]
WIDTH, HEIGHT = 2.5e-3, 2.5e-3  # fluid box [m]


def young_laplace(b, theta, n_steps=8000):
    """Integrates the shape of apex radius b to psi = theta [rad].

    Returns the contact radius, the height, the volume and the height of
    the centroid above the substrate."""
    c = (RHO_L - RHO_G) * G / SIGMA
    ds = 2.0 * b * theta / n_steps  # twice the arc of the sphere of radius b

    def rhs(y):
        r, z, psi, vol, mom = y
        sin_over_r = math.sin(psi) / r if r > 1e-9 * R else 1.0 / b
        return (math.cos(psi), math.sin(psi), 2.0 / b + c * z - sin_over_r,
                math.pi * r * r * math.sin(psi),
                math.pi * r * r * z * math.sin(psi))

    y = (1e-9 * R, 0.0, 1e-9 * R / b, 0.0, 0.0)
    for _ in range(n_steps):
        k1 = rhs(y)
        k2 = rhs(tuple(a + 0.5 * ds * k for a, k in zip(y, k1)))
        k3 = rhs(tuple(a + 0.5 * ds * k for a, k in zip(y, k2)))
        k4 = rhs(tuple(a + ds * k for a, k in zip(y, k3)))
        y_new = tuple(a + ds / 6.0 * (p + 2 * q + 2 * s + t)
                      for a, p, q, s, t in zip(y, k1, k2, k3, k4))
        if y_new[2] >= theta:
            # linear interpolation to psi = theta
            w = (theta - y[2]) / (y_new[2] - y[2])
            y = tuple(a + w * (n - a) for a, n in zip(y, y_new))
            r, z, _, vol, mom = y
            return r, z, vol, z - mom / vol
        y = y_new
    raise RuntimeError("the shape did not reach the contact angle")


def static_solution(theta, iterations=80, n_steps=8000):
    volume = 2.0 / 3.0 * math.pi * R ** 3
    lo, hi = 0.5 * R, 3.0 * R
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if young_laplace(mid, theta, n_steps)[2] > volume:
            hi = mid
        else:
            lo = mid
    b = 0.5 * (lo + hi)
    r, h, _, zc = young_laplace(b, theta, n_steps)
    return {"apex radius": b, "contact radius": r, "height": h,
            "centroid": zc}


def apparent_angle(shift):
    """The contact angle [degrees] of the static shape whose centroid lies
    @p shift [m] from the hemisphere's: the angle the drop of a run has
    come to, read from its centroid, which unlike the wetted radius is not
    quantised by the mesh."""
    return angle_of_centroid(3 * R / 8 + shift)


def cap_centroid(theta):
    """Height of the centroid above the substrate [m] of the spherical cap
    of the hemisphere's volume meeting the substrate at theta [rad]."""
    volume = 2.0 / 3.0 * math.pi * R ** 3
    c = math.cos(theta)
    radius = (3.0 * volume / (math.pi * (2.0 - 3.0 * c + c ** 3))) ** (1 / 3)
    h = radius * (1.0 - c)
    return 3.0 * (2.0 * radius - h) ** 2 / (4.0 * (3.0 * radius - h)) - (
        radius - h)


def angle_of_centroid(centroid):
    """The contact angle [degrees] of the static shape with this centroid
    (bisection in (10, 170) degrees; the centroid rises with the angle)."""
    lo, hi = 10.0, 170.0
    for _ in range(24):
        mid = 0.5 * (lo + hi)
        if static_solution(math.radians(mid), 50, 2000)["centroid"] > centroid:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def weight(liquid_volume):
    """Weight of the fluid [N]: the liquid of the run's phase field (the
    diffuse profile holds about 1 % more than the sharp hemisphere) and the
    air of the rest of the box."""
    fluid_volume = math.pi * WIDTH ** 2 * HEIGHT
    return G * (RHO_L * liquid_volume
                + RHO_G * (fluid_volume - liquid_volume))


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    args = sys.argv[1:]
    angle = 90.0
    reference = None
    while args[:1] in (["--angle"], ["--reference"]):
        if len(args) < 2:
            sys.exit("sessile_drop.py: %s needs a value" % args[0])
        if args[0] == "--angle":
            angle = float(args[1])
            if not 0.0 < angle < 180.0:
                sys.exit("sessile_drop.py: --angle must lie in (0, 180)")
        else:
            reference = args[1]
        args = args[2:]
    folder = args[0] if len(args) > 0 else os.path.join(
        root, "output_sessile_drop")
    figure = args[1] if len(args) > 1 else os.path.join(
        root, "doc", "figures", "sessile_drop.png")
    s = static_solution(math.radians(angle))
    print("static solution (Young-Laplace, %g degrees):" % angle)
    print("  apex radius %.4e m, contact radius %.4e m, height %.4e m"
          % (s["apex radius"], s["contact radius"], s["height"]))
    print("  centroid %.4e m (hemisphere %.4e m, shift %.3e m)"
          % (s["centroid"], 3 * R / 8, s["centroid"] - 3 * R / 8))

    with open(os.path.join(folder, "time_series.csv")) as f:
        rows = list(csv.DictReader(f))
    s["weight"] = weight(float(rows[0]["liquid_volume"]))
    print("  weight of the fluid %.4e N" % s["weight"])
    t = [float(r["time"]) for r in rows]
    load = [-float(r["interface_force_y"]) for r in rows]
    yc = [float(r["centroid_y"]) for r in rows]
    shift = [y - yc[0] for y in yc]
    rw = [float(r["wetted_radius"]) for r in rows]
    rw_shift = [x - rw[0] for x in rw]
    rw_static = s["contact radius"] - R
    ke = [float(r["fluid_kinetic_energy"]) for r in rows]
    vr = [float(r["max_radial_velocity"]) for r in rows]

    print("%9s %11s %9s %13s %9s %12s %12s" %
          ("t [ms]", "load [N]", "/weight", "shift/static", "dr_w [um]",
           "E_kin [J]", "max v_r"))
    n = len(rows)
    for k in sorted(set([1] + list(range(0, n, max(1, n // 10))) + [n - 1])):
        if t[k] <= 0.:
            continue
        print("%9.2f %11.4e %9.4f %13.3f %9.1f %12.3e %12.3e" %
              (1e3 * t[k], load[k], load[k] / s["weight"],
               shift[k] / (s["centroid"] - 3 * R / 8), 1e6 * rw_shift[k], ke[k],
               vr[k]))

    print("apparent contact angle from the last centroid: %.2f degrees "
          "(prescribed %g)" % (apparent_angle(shift[-1]), angle))
    if reference is not None:
        with open(os.path.join(reference, "time_series.csv")) as f:
            cap = float(next(csv.DictReader(f))["centroid_y"])
        offset = cap - cap_centroid(math.radians(angle))
        pull = 2.0 * math.pi * s["contact radius"] * SIGMA
        sine = math.sin(math.radians(angle)) + (load[-1] - s["weight"]) / pull
        print("with the exact cap's profile shift (%.2f um): %.2f degrees; "
              "from the load: %.2f degrees" %
              (1e6 * offset, angle_of_centroid(yc[-1] - offset),
               math.degrees(math.asin(min(1.0, sine)))))

    fig, ax = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    ms = [1e3 * x for x in t]
    ax[0, 0].plot(ms[1:], [x / s["weight"] for x in load[1:]])
    ax[0, 0].axhline(1.0, color="k", lw=0.8, ls="--")
    ax[0, 0].set_ylabel("load / weight of the fluid")
    ax[0, 1].plot(ms, [1e6 * x for x in shift], label="impinge")
    ax[0, 1].axhline(1e6 * (s["centroid"] - 3 * R / 8), color="k", lw=0.8,
                     ls="--", label="Young-Laplace")
    ax[0, 1].set_ylabel("centroid shift [um]")
    ax[0, 1].legend()
    ax[1, 0].semilogy(ms[1:], ke[1:])
    ax[1, 0].set_ylabel("fluid kinetic energy [J]")
    ax[1, 1].plot(ms, [1e6 * x for x in rw_shift], label="impinge")
    ax[1, 1].axhline(1e6 * rw_static, color="k", lw=0.8, ls="--",
                     label="Young-Laplace")
    ax[1, 1].set_ylabel("wetted radius - its initial value [um]")
    ax[1, 1].legend()
    for a in ax[1]:
        a.set_xlabel("t [ms]")
    fig.suptitle("Sessile drop, R = 1 mm, Bond 0.14, contact angle %g "
                 "degrees, on an elastic substrate" % angle)
    fig.tight_layout()
    fig.savefig(figure, dpi=120)
    print("wrote", figure)


if __name__ == "__main__":
    main()
