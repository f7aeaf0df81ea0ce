#!/bin/bash
# Usage: [CASE=name] [LEVEL=l] contrib/benchmark_time_step.sh [CFL numbers]
#   CASE         the case file prm/CASE.prm, default droplet_impact_two_way
#                (droplet_impact_rigid: the rigid wall)
#   LEVEL        the case's maximum refinement level and contact-zone level
#                (4: finest cell R/32, 5: R/64), default the case file's own
#   END_TIME     end time of the runs [s], default the case file's own
#   SCHEME       Time stepping/Scheme of the runs (theta, BDF2), default the
#                case file's own
#   CFL numbers  Courant targets of the runs, default "0.5 0.25 0.125"
# Time-step study of the seed's droplet impact: the case file run through at
# each CFL number on NP ranks (default 2). Prints one row per run: steps,
# Newton updates (largest in a step), FGMRES iterations, wall time, and the
# peaks of time_series.csv over the run with the t* at which each is reached:
# wall pressure, interface pressure, compressive sigma_zz and von Mises
# stress (the last three with a solid), each also relative to the run at the
# smallest CFL number; then the same peaks up to t* = 0.05, the seed's
# range; then the wall pressure at t* = 0, 0.01, 0.03, 0.05 and sigma_zz at
# t* = 0.03 (linear in time between the steps), the histories to compare
# where the peaks are one-step jumps. Nothing here is part of the test
# suite; the figures go into doc/coupling.md.
set -e
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
cfls="${1:-0.5 0.25 0.125}"
case_name="${CASE:-droplet_impact_two_way}"
work="${BENCHMARK_DIR:-$IMPINGE_BUILD/benchmark_time_step}"
mkdir -p "$work"
cd "$work"
impinge_build > /dev/null

names=()
for cfl in $cfls; do
  name="${case_name}${LEVEL:+_level$LEVEL}${SCHEME:+_$SCHEME}_cfl$cfl"
  names+=("$name")
  impinge_benchmark_prm "$case_name" "$name" "$LEVEL"
  printf 'subsection Time stepping\n  set CFL number = %s\n' "$cfl" >> "$name.prm"
  [ -n "$END_TIME" ] && printf '  set End time = %s\n' "$END_TIME" >> "$name.prm"
  [ -n "$SCHEME" ] && printf '  set Scheme = %s\n' "$SCHEME" >> "$name.prm"
  printf 'end\n' >> "$name.prm"
  printf 'subsection Output\n  set Progress = false\nend\n' >> "$name.prm"
  start=$(date +%s.%N)
  mpirun -np "${NP:-2}" "$IMPINGE_BUILD/impinge" "$name.prm" | grep '^benchmark:' \
    > "$name.benchmark"
  end=$(date +%s.%N)
  echo "$start $end" >> "$name.benchmark"
done

/usr/bin/python3 - "${names[@]}" <<'PY'
import csv, os, sys

peaks = ["max_wall_pressure", "max_interface_pressure", "max_sigma_zz",
         "max_von_mises"]

def read(name):
    with open(name + ".benchmark") as f:
        line, times = f.read().splitlines()[:2]
    fields = line.split()[1:]
    d = {fields[i]: float(fields[i + 1]) for i in range(0, len(fields) - 1, 2)}
    start, end = map(float, times.split())
    d["wall"] = end - start
    with open(os.path.join(name, "time_series.csv")) as f:
        rows = list(csv.DictReader(f))
    d["largest_newton"] = max(int(r["newton_iterations"]) for r in rows)
    d["cfl"] = name.rsplit("_cfl", 1)[1]
    times = [float(r["t_star"]) for r in rows]
    d["history"] = {}
    for column, at in [("max_wall_pressure", t) for t in (0., 0.01, 0.03, 0.05)] \
            + [("max_sigma_zz", 0.03)]:
        if rows[0].get(column) and times[0] <= at <= times[-1]:
            k = next(i for i, t in enumerate(times) if t >= at)
            lo, hi = max(k - 1, 0), k
            w = 0. if hi == lo else (at - times[lo]) / (times[hi] - times[lo])
            d["history"][column, at] = (1 - w) * float(rows[lo][column]) \
                + w * float(rows[hi][column])
    for limit in (None, 0.05):
        for p in peaks:
            values = [(float(r[p]), float(r["t_star"])) for r in rows
                      if r.get(p) and (limit is None or float(r["t_star"]) <= limit)]
            d[p, limit] = max(values) if values and max(values)[0] > 0 else None
    return d

runs = [read(n) for n in sys.argv[1:]]
finest = runs[-1]
for limit in (None, 0.05):
    used = [p for p in peaks if finest[p, limit] is not None]
    print("\npeaks " + ("over the run" if limit is None else f"to t* = {limit}"))
    print("| CFL | steps | Newton (largest per step) | FGMRES | wall s | "
          + " | ".join(f"{p} MPa (t*), vs CFL {finest['cfl']}" for p in used)
          + " |")
    print("|---" * (5 + len(used)) + "|")
    for d in runs:
        cells = []
        for p in used:
            value, t = d[p, limit]
            rel = value / finest[p, limit][0] - 1
            cells.append(f"{value / 1e6:.3f} ({t:.4f}), {100 * rel:+.2f} %")
        print(f"| {d['cfl']} | {int(d['steps'])} | {int(d['newton'])} "
              f"({d['largest_newton']}) | {int(d['linear'])} | {d['wall']:.1f} | "
              + " | ".join(cells) + " |")
keys = [k for k in finest["history"] if finest["history"][k] > 0]
print("\nat fixed t* (MPa)")
print("| CFL | " + " | ".join(f"{c}({t:g})" for c, t in keys) + " |")
print("|---" * (1 + len(keys)) + "|")
for d in runs:
    print(f"| {d['cfl']} | " + " | ".join(
        f"{d['history'][k] / 1e6:.2f}" if k in d["history"] else "-" for k in keys)
        + " |")
PY
