#!/usr/bin/python3
"""The 3D CALM buoy's coupled relaxation as it goes (issue 13, cases/calm_buoy): a run still in its relaxation,
or one stopped in it, has no transient rows for scripts/moored_body_analysis_3d.py (its probes, the level gauge
among them, sample the transient only). This reads the relaxation's rows instead.

Usage: /usr/bin/python3 scripts/calm_buoy_relaxation.py CASE.yaml RUN_DIR [--png OUT.png] [--json OUT.json]
           [--average S]

Per FE output row of the relaxation: the keel centre's height, each fairlead tension against the elastic
catenary at the fairlead where the run put it (scripts/moored_body_analysis.py, cable_catenary), and from the
SPH history the fluid's vertical force on the buoy against M g + sum V_cat (the equilibrium), the fluid's kinetic
energy against its peak, and particles_through_structure. The water level away from the buoy is taken from the
last particle frame: the highest fluid particle within dp of the level gauge's column plus dp/2 (an estimate: the
gauge's own level is not sampled in the relaxation), and the draft from it against Archimedes, rho g pi r^2 d =
M g + sum V_cat. The last `--average` seconds (default 1) are averaged for the printed figures. It reads a live
run: a last CSV row being written is dropped, HDF5 is opened without its file lock.
"""
import argparse
import io
import json
import math
import os
import re
import sys

import numpy as np

os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")  # a live job's particles.h5 (docs/notes/issue-13.md)
import yaml  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from moored_body_analysis import cable_catenary  # noqa: E402


def read_live_csv(path):
    """The CSV's columns (units stripped), without a last row that is still being written."""
    with open(path) as f:
        lines = f.read().split("\n")
    header = [h.split(" [")[0] for h in lines[0].split(",")]
    body = [ln for ln in lines[1:] if ln.count(",") == len(header) - 1]
    data = np.genfromtxt(io.StringIO("\n".join(body)), delimiter=",", ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case")
    ap.add_argument("run")
    ap.add_argument("--png", default=None)
    ap.add_argument("--json", default=None)
    ap.add_argument("--average", type=float, default=1.0)
    args = ap.parse_args()
    case = yaml.safe_load(open(args.case))
    st = case["structure"]
    g = abs(float(case["gravity"][2]))
    rho = float(case["fluid"]["density"])
    dp = float(case["numerics"]["particle_spacing"])
    body = [p for p in st["parts"] if p["type"] == "rigid"][0]
    radius = float(body["shape"]["cylinder"]["radius"])
    mass = float(body["mass"])
    fe = read_live_csv(os.path.join(args.run, "fe", "history.csv"))
    sph = read_live_csv(os.path.join(args.run, "sph", "history.csv"))
    rf, rs = fe["phase"] == 0, sph["phase"] == 0
    t, ts = fe["t"][rf], sph["t"][rs]
    if t.size < 2:
        sys.exit(f"{args.run}: no relaxation rows yet")
    last = t >= t[-1] - args.average - 1e-9
    lines = [p for p in st["parts"] if p["type"] == "cable"]
    err, v_cat, t_cat = {}, np.zeros(t.size), {}
    for part in lines:
        nm = part["name"]
        anchor = np.array(part["line"]["from"], float)
        e, tc = np.empty(t.size), np.empty(t.size)
        for i in range(t.size):
            fl = np.array([fe[f"{nm}.fairlead_{c}"][rf][i] for c in "xyz"])
            r = cable_catenary(part, st.get("materials", {}), g, st.get("seabed"), float(np.hypot(*(fl[:2] - anchor[:2]))),
                               fl[2] - anchor[2], fe[f"{nm}.fairlead_tension"][rf][i])
            e[i], tc[i] = r["error"], r["T_cat_N"]
            v_cat[i] += r["V_cat_N"]
        err[nm], t_cat[nm] = e, tc
    keel = fe["keel_centre.z"][rf]
    weight = mass * g
    fz = sph["contact_force_z"][rs]
    ke = sph["kinetic_energy"][rs]
    crossings = sph["particles_through_structure"][rs]
    lasts = ts >= ts[-1] - args.average - 1e-9
    out = {"t_relaxation_s": float(t[-1]), "duration_s": float(case["coupling"]["relaxation"]["duration"]),
           "keel_z_m": float(np.mean(keel[last])), "keel_z_drift_m_over_average": float(keel[last][-1] - keel[last][0]),
           "fairlead_tension_error": {k: float(np.mean(v[last])) for k, v in err.items()},
           "sum_V_cat_N": float(np.mean(v_cat[last])),
           "fluid_force_z_N": float(np.nanmean(fz[lasts])), "weight_plus_V_N": float(weight + np.mean(v_cat[last])),
           "kinetic_energy_over_peak": float(ke[-1] / np.max(ke)),
           "particles_through_structure": int(crossings[-1])}
    # the water level from the last particle frame (see the docstring)
    try:
        import h5py
        xdmf = open(os.path.join(args.run, "sph", "particles.xdmf")).read()
        nframes = len(re.findall(r"<Time Value=", xdmf))
        gauge = [p for p in case["probes"] if p["name"] == "level"][0]["position"]
        with h5py.File(os.path.join(args.run, "sph", "particles.h5"), "r") as f:
            grp = f[f"frame_{nframes - 1:06d}"]
            x, kind = grp["points"][:], grp["kind"][:].ravel()
            tf = float(re.findall(r'<Time Value="([^"]+)"', xdmf)[-1])
        col = (kind == 0) & (np.hypot(x[:, 0] - gauge[0], x[:, 1] - gauge[1]) < dp)
        level = float(x[col, 2].max() + dp / 2)
        d_arch = (weight + out["sum_V_cat_N"]) / (rho * g * math.pi * radius ** 2)
        out.update({"level_frame_t_s": tf, "level_estimate_m": level, "draft_estimate_m": level - float(keel[-1]),
                    "draft_archimedes_m": d_arch, "draft_error_estimate": (level - float(keel[-1])) / d_arch - 1})
    except (OSError, KeyError, IndexError, ValueError) as e:
        print(f"no level from the particles: {e}")
    print(json.dumps(out, indent=1))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)
    if args.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
        ax[0].plot(t, keel); ax[0].set_ylabel("keel centre z [m]")
        for nm, e in err.items():
            ax[1].plot(t, 100 * e, lw=0.8, label=nm)
        ax[1].axhspan(-2, 2, color="g", alpha=0.1); ax[1].set_ylabel("T_FE / T_cat - 1 [%]"); ax[1].legend(fontsize=6, ncol=3)
        ax[1].set_ylim(-50, 50)
        ax[2].plot(ts, fz / 1e6, label="fluid force z"); ax[2].plot(t, (weight + v_cat) / 1e6, "k--", lw=0.8, label="M g + sum V_cat")
        ax[2].set_ylabel("[MN]"); ax[2].legend(fontsize=7)
        ax[3].semilogy(ts, ke / np.max(ke), label="fluid E_k / peak"); ax[3].set_ylabel("E_k / peak")
        ax3b = ax[3].twinx(); ax3b.plot(ts, crossings, "r", lw=0.8); ax3b.set_ylabel("particles through", color="r")
        ax[3].set_xlabel("t [s] (relaxation)")
        fig.suptitle(f"{case['name']}: the coupled relaxation to t = {t[-1]:.1f} s of {out['duration_s']:g} s")
        fig.tight_layout()
        fig.savefig(args.png, dpi=100)


if __name__ == "__main__":
    main()
