#!/usr/bin/python3
"""Hydrostatic restoring moment of a floating square held at a tilt (issue 4): the coupled SPH-FE result
against Archimedes, at several particle spacings.

Usage: /usr/bin/python3 scripts/float_restoring_moment.py [--case cases/float_square_quarter/case.yaml]
           [--angles 20,26.565,33] [--spacings 0.01,0.005,0.0025] [--relaxation 1.5] [--out DIR] [--reuse]

For each spacing dp and tilt theta (degrees of a face from the horizontal) it writes a copy of the case
with the square drawn at theta, the particles at dp (contact dp_avg = dp, nodes at dp/4, as the case
does), a probe of the fluid's moment on the body about its centre of mass, and a transient of one output
interval. The coupled relaxation holds the rotation and leaves the heave free, so at its end the moment is
the fluid's restoring moment at that tilt. The reference is Archimedes: the submerged part of the square
at the draft that displaces the body's weight, M = W (x_B - x_G) (FORMULAS.md 5.1). The script prints the
moment against the reference and the water level the SPH's deep pressure extrapolates to, the tilt at which the SPH moment vanishes (a linear fit through the
tilts), and writes DIR/restoring_moment.csv and DIR/restoring_moment.png.

The tilt where the held moment vanishes is the statics of the model: if it matches the free run's final
tilt, the free run's error is a hydrostatic bias of the discretisation, not a stall or a slow settling.
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("--case", default=os.path.join(root, "cases", "float_square_quarter", "case.yaml"))
ap.add_argument("--angles", default="20,26.565,33", help="tilts of a face from the horizontal [deg]")
ap.add_argument("--spacings", default="0.01,0.005,0.0025", help="particle spacings [m]")
ap.add_argument("--relaxation", type=float, default=1.5, help="relaxation duration [s]")
ap.add_argument("--average", type=float, default=0.25, help="average the moment over the last ... s of relaxation")
ap.add_argument("--out", default=os.path.join(root, "out", "float_restoring_moment"))
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--launcher", help="the wavestrike launcher (default: BUILD/bin/wavestrike)")
ap.add_argument("--job-timeout", type=int, help="passed to `wavestrike run --timeout` [s]")
ap.add_argument("--interface", choices=["contact_potential", "boundary_particles"],
                help="the case copies' interface model (default: the case's own)")
ap.add_argument("--contact-scaling", choices=["constant", "pressure"],
                help="the case copies' contact.scaling (default: the case's own; pressure: K from each particle's pressure)")
ap.add_argument("--check-moment", type=float, metavar="TOL_NM",
                help="exit 1 unless every held run's moment is Archimedes' within TOL_NM [N m/m]")
ap.add_argument("--expect-moment-miss", action="store_true",
                help="with --check-moment: a known shortfall; exit 1 unless every moment misses the limit (a "
                     "failed run still exits 1)")
ap.add_argument("--reuse", action="store_true", help="take existing runs' output instead of running them again")
ap.add_argument("--check-heave", type=float, metavar="TOL_DP",
                help="exit 1 unless every held run's centre height is Archimedes' within TOL_DP particle spacings "
                     "and the fluid's vertical force is the weight within 1 %% (the water level from the SPH's own "
                     "fluid volume, sum m/rho); the moment is reported, not checked")
args = ap.parse_args()
angles = [float(a) for a in args.angles.split(",")]
spacings = [float(s) for s in args.spacings.split(",")]
os.makedirs(args.out, exist_ok=True)
launcher = args.launcher or os.path.join(args.build, "bin", "wavestrike")
text = open(args.case).read()


def one(pattern, repl, s, what):
    s, n = re.subn(pattern, repl, s, flags=re.M)
    if n == 0:
        sys.exit(f"{args.case}: found no {what} to replace")
    return s


# The square as the case draws it: side, centre and mass.
pts = re.search(r"polygon:\s*\{points:\s*(\[\[.*?\]\])", text)
if not pts:
    sys.exit(f"{args.case}: expected the float as a 'polygon: {{points: [...]}}'")
square = np.array(json.loads(pts.group(1)))
centre = square.mean(axis=0)
side = float(np.linalg.norm(square[1] - square[0]))
mass = float(re.search(r"^\s*mass:\s*([0-9.eE+-]+)", text, re.M).group(1))
box = re.search(r"box:\s*\{min:\s*\[([^\]]*)\],\s*max:\s*\[([^\]]*)\]\}", text)
tank_width = float(box.group(2).split(",")[0]) - float(box.group(1).split(",")[0])  # the fluid's box
rho = float(re.search(r"^\s*density:\s*([0-9.eE+-]+)", text, re.M).group(1))
g = 9.81


def square_at(theta_deg):
    t = math.radians(theta_deg)
    c, s = math.cos(t), math.sin(t)
    h = side / 2
    return np.array([[centre[0] + c * x - s * y, centre[1] + s * x + c * y] for x, y in ((-h, -h), (h, -h), (h, h), (-h, h))])


def clip_below(poly, level):
    """Sutherland-Hodgman: the part of a polygon below y = level."""
    out = []
    for i in range(len(poly)):
        a, b = poly[i], poly[(i + 1) % len(poly)]
        if a[1] <= level:
            out.append(a)
        if (a[1] <= level) != (b[1] <= level):
            out.append(a + (level - a[1]) / (b[1] - a[1]) * (b - a))
    return np.array(out)


def area_centroid(poly):
    x, y = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cr = x * y1 - x1 * y
    a = cr.sum() / 2
    return a, np.array([((x + x1) * cr).sum(), ((y + y1) * cr).sum()]) / (6 * a)


def archimedes_draft(theta_deg):
    """The square at the draft that floats it: (waterline height above G [m], moment of the buoyancy about
    G [N m per metre])."""
    p = square_at(theta_deg) - centre
    need = mass / rho
    lo, hi = p[:, 1].min(), p[:, 1].max()
    for _ in range(100):
        level = 0.5 * (lo + hi)
        sub = clip_below(p, level)
        a = area_centroid(sub)[0] if len(sub) > 2 else 0.0
        lo, hi = (level, hi) if a < need else (lo, level)
    _, b = area_centroid(clip_below(p, level))
    return level, b[0] * mass * g  # r x F with r = B - G and F = (0, W)


def archimedes_moment(theta_deg):
    return archimedes_draft(theta_deg)[1]


def case_copy(dp, theta):
    p = square_at(theta)
    poly = "[" + ", ".join(f"[{x:.7f}, {y:.7f}]" for x, y in p) + "]"
    s = re.sub(r"(polygon:\s*\{points:\s*)\[\[.*?\]\]", lambda m: m.group(1) + poly, text)
    s = one(r"^(\s*particle_spacing:\s*)[0-9.eE+-]+", rf"\g<1>{dp:g}", s, "particle_spacing")
    s = one(r"^(\s*dp_avg:\s*)[0-9.eE+-]+", rf"\g<1>{dp:g}", s, "contact dp_avg")
    s = one(r"node_spacing:\s*[0-9.eE+-]+", f"node_spacing: {dp / 4:g}", s, "node_spacing")
    # one output interval of transient: the result is the relaxed state
    s = one(r"(\bend:\s*)[0-9.eE+-]+", r"\g<1>0.02", s, "time end")
    s = one(r"(relaxation:\s*\{duration:\s*)[0-9.eE+-]+", rf"\g<1>{args.relaxation:g}", s, "coupling relaxation duration")
    s = one(r"^(\s*)probes:\n", r"\1probes:\n\1  - {name: moment, body: float, quantity: interface_moment}\n", s, "probes")
    s = one(r"^name:\s*(\S+)", rf"name: \1_held_{theta:g}deg_dp{dp:g}", s, "name")
    if args.contact_scaling:
        s = re.sub(r"^\s*scaling:.*\n", "", s, flags=re.M)
        s = one(r"^(\s*)(design_pressure:.*\n)", rf"\1\2\1scaling: {args.contact_scaling}\n", s, "contact design_pressure")
    if args.interface:
        s = re.sub(r"^interface:.*\n", "", s, flags=re.M)
        s = one(r"^(structure:)", rf"interface: {args.interface}\n\1", s, "structure section")
    return s


def waterline_breakdown(run_dir, dp_run):
    """From the relaxed states: the fluid's hydrostatic level (the zero of a linear fit of the particle
    pressure against height, deep and away from the body), the node pressures p = -f.n / ds along the
    surface, and the hydrostatic pressure at that level on the nodes as they stand (for the plot: the
    level is fitted, so it is a picture of where the pressure departs, not a second reference)."""
    import h5py
    with h5py.File(os.path.join(run_dir, "fe", "relaxed.h5")) as fe, h5py.File(os.path.join(run_dir, "sph", "relaxed.h5")) as sph:
        x = np.array(fe["x"]).reshape(-1, 2)
        f = np.array(fe["f_interface"]).reshape(-1, 2)
        px = np.array(sph["x"]).reshape(-1, 2)
        fluid = np.array(sph["i_kind"]) == 0
        p = np.array(sph["p"])
        fluid_volume = float(np.sum(np.array(sph["mass"])[fluid] / np.array(sph["rho"])[fluid]))
    cg = x.mean(axis=0)  # the nodes of a uniform square: their mean is its centre of mass
    away = fluid & (np.abs(px[:, 0] - cg[0]) > 1.5 * side) & (px[:, 1] < cg[1] - side)
    slope, intercept = np.polyfit(px[away, 1], p[away], 1)
    level = -intercept / slope
    # the free surface's own departure from hydrostatic, away from the body: the top particle layer
    top = fluid & (np.abs(px[:, 0] - cg[0]) > 1.5 * side) & (level - px[:, 1] < dp_run)
    top_excess = float(np.mean(p[top] - rho * g * (level - px[top, 1]))) / (rho * g * dp_run)
    ds = 0.5 * np.linalg.norm(np.roll(x, -1, 0) - np.roll(x, 1, 0), axis=1)
    tangent = np.roll(x, -1, 0) - np.roll(x, 1, 0)
    normal = np.stack([tangent[:, 1], -tangent[:, 0]], 1) / np.linalg.norm(tangent, axis=1)[:, None]
    if np.mean(np.sum((x - cg) * normal, 1)) < 0:
        normal = -normal
    p_hyd = rho * g * np.clip(level - x[:, 1], 0, None)
    depth = level - x[:, 1]
    return {"level": level, "top_layer_excess": top_excess, "depth": depth, "fluid_volume": fluid_volume,
            "centre_y": float(cg[1]), "force_y": float(f[:, 1].sum()), "p_node": -np.sum(f * normal, 1) / ds,
            "p_hyd": p_hyd, "arc": np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])}


def relaxed_moment(history):
    rows = list(csv.DictReader(open(history)))
    col = next(k for k in rows[0] if k.startswith("moment"))
    relax = [(float(r["t [s]"]), float(r[col])) for r in rows if r["phase [0 relaxation 1 transient]"].startswith("0")]
    t_end = relax[-1][0]
    window = [m for t, m in relax if t >= t_end - args.average - 1e-12]
    # the fluctuation over the averaging window tells whether the relaxation had settled
    return float(np.mean(window)), float(np.std(window))


results = []
breakdowns = {}
for dp in spacings:
    for theta in angles:
        label = f"dp_{dp:g}_theta_{theta:g}"
        d = os.path.join(args.out, label)
        case = os.path.join(args.out, label + ".yaml")
        if not (args.reuse and os.path.exists(os.path.join(d, "fe", "history.csv"))):
            with open(case, "w") as f:
                f.write(case_copy(dp, theta))
            print(f"== {label}: wavestrike run {case} --out {d}", flush=True)
            extra = ["--timeout", str(args.job_timeout)] if args.job_timeout else []
            rc = subprocess.call([launcher, "run", case, "--out", d] + extra)
            if rc != 0:
                sys.exit(f"{label}: the run failed (exit {rc}); see {d}")
        m, sd = relaxed_moment(os.path.join(d, "fe", "history.csv"))
        wall = json.load(open(os.path.join(d, "summary.json"))).get("wall_s", float("nan"))
        wb = waterline_breakdown(d, dp)
        breakdowns[(dp, theta)] = wb
        results.append({"dp_m": dp, "theta_deg": theta, "moment_sph_Nm": m, "moment_sph_std_Nm": sd,
                        "moment_archimedes_Nm": archimedes_moment(theta),
                        "water_level_m": wb["level"], "top_layer_excess_rho_g_dp": wb["top_layer_excess"],
                        # Archimedes' heave: the still-water level holds the fluid's own volume and the
                        # displaced volume m/rho across the tank; the centre sits at that level minus the
                        # waterline's height above G at the held tilt
                        "centre_y_sph_m": wb["centre_y"],
                        "centre_y_archimedes_m": (wb["fluid_volume"] + mass / rho) / tank_width - archimedes_draft(theta)[0],
                        "force_y_sph_N": wb["force_y"], "wall_s": wall})

with open(os.path.join(args.out, "restoring_moment.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(results[0]))
    w.writeheader()
    w.writerows(results)

print(f"\nsquare {side:g} m, mass {mass:g} kg/m; moment about G [N m/m], averaged over the last {args.average:g} s of a "
      f"{args.relaxation:g} s relaxation")
print("(water level: where the deep particles' pressure extrapolates to zero; top layer: the mean pressure of the\n"
      " particles within dp of it, away from the body, above that hydrostatic line, in rho g dp)")
print(f"{'dp [m]':>8} {'tilt':>8} {'SPH':>11} {'(std)':>9} {'Archimedes':>11} {'SPH - Arch.':>12} {'water level':>12} {'top layer':>10}")
zero_tilts = {}
for r in results:
    print(f"{r['dp_m']:8g} {r['theta_deg']:8.3f} {r['moment_sph_Nm']:11.5f} {r['moment_sph_std_Nm']:9.5f} "
          f"{r['moment_archimedes_Nm']:11.5f} {r['moment_sph_Nm'] - r['moment_archimedes_Nm']:12.5f} {r['water_level_m']:12.5f} {r['top_layer_excess_rho_g_dp']:+10.2f}")
for dp in spacings:
    rs = [r for r in results if r["dp_m"] == dp]
    if len(rs) >= 2:
        k, m0 = np.polyfit([r["theta_deg"] for r in rs], [r["moment_sph_Nm"] for r in rs], 1)
        zero_tilts[dp] = -m0 / k
        print(f"dp {dp:g} m: the SPH moment vanishes at {zero_tilts[dp]:.2f} deg from the face "
              f"(linear fit; slope {k:.5f} N m/deg)")
if len(angles) >= 2:
    ka, ma = np.polyfit(angles, [archimedes_moment(a) for a in angles], 1)
    print(f"Archimedes: zero at {-ma / ka:.2f} deg by the same linear fit (exact equilibrium: the table in "
          f"reference-data/float_stability)")

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 4.4))
fine = np.linspace(min(angles) - 2, max(angles) + 2, 200)
ax.plot(fine, [archimedes_moment(a) for a in fine], "k-", label="Archimedes")
for dp in spacings:
    rs = [r for r in results if r["dp_m"] == dp]
    ax.errorbar([r["theta_deg"] for r in rs], [r["moment_sph_Nm"] for r in rs], yerr=[r["moment_sph_std_Nm"] for r in rs],
                marker="o", ls="--", capsize=3, label=f"SPH-FE, dp = {dp:g} m (a/{side / dp:.0f})")
ax.axhline(0, color="0.6", lw=0.8)
ax.set_xlabel("tilt of a face from the horizontal [deg] (held)")
ax.set_ylabel("restoring moment about G [N m/m]")
ax.set_title(f"{os.path.basename(os.path.dirname(os.path.abspath(args.case)))}: held-tilt moment")
ax.legend(fontsize=8)
# node pressure against hydrostatic along the wetted surface, at the tilt nearest the exact equilibrium
theta_show = min(angles, key=lambda a: abs(a - 26.565))
for dp in spacings:
    wb = breakdowns[(dp, theta_show)]
    # one particle's force lands on the few nodes nearest it: node by node the pressure is noisy, so it is
    # shown as the mean over bins one particle spacing long
    edges = np.arange(0, wb["arc"].max() + dp, dp)
    which = np.digitize(wb["arc"], edges)
    centres, means = [], []
    for k in np.unique(which):
        sel = (which == k) & (wb["depth"] > -2 * dp)
        if sel.any() and wb["depth"][which == k].max() > -dp:
            centres.append(wb["arc"][which == k].mean())
            means.append(wb["p_node"][which == k].mean())
    ax2.plot(centres, means, "o-", ms=3, lw=0.8, label=f"SPH-FE, dp = {dp:g} m (mean over dp)")
wb = breakdowns[(spacings[-1], theta_show)]
wet = wb["depth"] > -2 * spacings[-1]
ax2.plot(wb["arc"], np.where(wet, wb["p_hyd"], np.nan), "k-", lw=0.8, label="hydrostatic at the SPH level")
ax2.set_xlabel("arc length along the surface from the first corner [m]")
ax2.set_ylabel("node pressure -f.n/ds [Pa]")
ax2.set_title(f"held at {theta_show:g} deg: where the moment comes from")
ax2.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(args.out, "restoring_moment.png"), dpi=120)
print(f"wrote {os.path.join(args.out, 'restoring_moment.csv')} and restoring_moment.png")

failed = []
if args.check_moment is not None:
    for r in results:
        dm = r["moment_sph_Nm"] - r["moment_archimedes_Nm"]
        ok = (abs(dm) <= args.check_moment) != args.expect_moment_miss
        print(f"check dp {r['dp_m']:g} tilt {r['theta_deg']:g}: moment {r['moment_sph_Nm']:+.5f} N m/m against Archimedes "
              f"{r['moment_archimedes_Nm']:+.5f} (difference {dm:+.5f}, limit {args.check_moment:g}"
              f"{', expected to miss it' if args.expect_moment_miss else ''}): {'ok' if ok else 'FAIL'}")
        if not ok:
            failed.append(r)
if args.check_heave is not None:
    for r in results:
        dz = r["centre_y_sph_m"] - r["centre_y_archimedes_m"]
        df = r["force_y_sph_N"] / (mass * g) - 1
        ok = abs(dz) <= args.check_heave * r["dp_m"] and abs(df) <= 0.01
        print(f"check dp {r['dp_m']:g} tilt {r['theta_deg']:g}: centre {r['centre_y_sph_m']:.5f} m against Archimedes "
              f"{r['centre_y_archimedes_m']:.5f} m ({dz / r['dp_m']:+.3f} dp, limit {args.check_heave:g}); vertical force "
              f"{r['force_y_sph_N']:.4f} N/m against the weight {mass * g:.4f} ({100 * df:+.2f} %, limit 1 %): "
              f"{'ok' if ok else 'FAIL'}")
        if not ok:
            failed.append(r)
sys.exit(1 if failed else 0)
