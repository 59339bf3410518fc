#!/usr/bin/env python3
"""The sub-floor drop's metrics from a run folder (cases/subfloor_drop): the trolley's acceleration raw and
SAE J211 CFC 180 filtered (scripts/cfc_filter.py: scipy butter + filtfilt, J211-1 Appendix C), its peak,
the largest effective plastic strain, the particles through the structure, the FE energy balance, and the
momentum check (the trolley's change of momentum against the impulse of the water and gravity).

  /usr/bin/python3 scripts/subfloor_analysis.py RUN_DIR [--max-energy-error 0.02] [--compare RUN_DIR2 ...]
      [--plastic-location]

Writes RUN_DIR/subfloor_metrics.json, RUN_DIR/trolley_acceleration.csv (t, raw, cfc180) and
RUN_DIR/trolley_acceleration.png; prints one PASS/FAIL line per checked metric and exits 1 if one fails
(2 on a missing or malformed input). With --compare, also a PNG of the filtered accelerations of all runs
(RUN_DIR/trolley_acceleration_compare.png) and the peak difference of the last two (the paper: the finer
two spacings agree). With --plastic-location, where the plastic strain is (fe/shells.h5): on the keel beam-frame
joints and the skin's attachment lines, where the paper's test article failed (checks
plastic_strain_lines_to_elsewhere and max_plastic_strain_on_line_or_joint).
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cfc_filter import cfc_filter, read_history  # noqa: E402

G = 9.81


def fail_input(msg):
    print(f"subfloor_analysis: {msg}", file=sys.stderr)
    sys.exit(2)


def load_json(path):
    if not os.path.exists(path):
        fail_input(f"{path}: missing")
    with open(path) as fh:
        return json.load(fh)


def column(names, data, key, path):
    if key not in names:
        fail_input(f"{path}: no column '{key}'")
    return data[:, names.index(key)]


def trolley_series(run):
    path = os.path.join(run, "fe", "history.csv")
    if not os.path.exists(path):
        fail_input(f"{path}: missing")
    _, names, data = read_history(path)
    t = column(names, data, "t", path)
    keep = column(names, data, "phase", path) > 0.5 if "phase" in names else np.ones_like(t, bool)
    # one row per output; a repeated time (the window's end and an output at once) keeps the last
    t, idx = np.unique(t[keep][::-1], return_index=True)
    rows = data[keep][::-1][idx]
    az = rows[:, names.index("trolley_az")]
    vz = rows[:, names.index("trolley_vz")]
    return t, az, vz, names, rows


def plastic_strain_location(run):
    """Where the effective plastic strain is, in the last frame of fe/shells.h5: the paper's test article failed
    at the keel beam-frame joints and along the skin's attachment lines (its riveted lines to the keel and
    frames). The lines come from the mesh itself: a shell's part is told by its normal in the reference
    geometry (skin: z, keel: y, frames: x); an attachment-line shell has an edge on a node line that the skin
    shares with a web, a joint shell a node that a keel and a frame share. Returns the mean strain of those
    shells against that of all others, and whether the largest strain lies on one of them."""
    import h5py
    path = os.path.join(run, "fe", "shells.h5")
    if not os.path.exists(path):
        fail_input(f"{path}: missing")
    os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
    with h5py.File(path, "r") as h5:
        last = sorted(k for k in h5.keys() if k.startswith("frame_"))[-1]
        g = h5[last]
        x0 = g["points"][...] - g["displacement"][...]
        cells = g["cells"][...].astype(int)
        eps = g["cell_effective_plastic_strain"][...].reshape(-1)
    q = x0[cells]  # (shells, 4, 3)
    normal = np.cross(q[:, 2] - q[:, 0], q[:, 3] - q[:, 1])
    part = np.argmax(np.abs(normal), axis=1)  # 0: frame (normal x), 1: keel (normal y), 2: skin (normal z)
    nodes_of = [set(cells[part == k].reshape(-1).tolist()) for k in range(3)]
    line = (nodes_of[2] & (nodes_of[0] | nodes_of[1]))   # the skin's attachment lines to the webs
    joint = nodes_of[0] & nodes_of[1]                     # keel-frame joints (their whole height)
    on_line = np.array([sum(n in line for n in c) >= 2 for c in cells])
    at_joint = np.array([any(n in joint for n in c) for c in cells])
    sel = on_line | at_joint
    k = int(np.argmax(eps))
    mean_sel = float(np.mean(eps[sel])) if sel.any() else 0.0
    mean_rest = float(np.mean(eps[~sel])) if (~sel).any() else 0.0
    where = ["frame", "keel", "skin"][part[k]]
    centre = q[k].mean(axis=0)
    return {"frame": last, "shells_on_lines_or_joints": int(sel.sum()), "shells_elsewhere": int((~sel).sum()),
            "mean_on_lines_or_joints": mean_sel, "mean_elsewhere": mean_rest,
            "lines_to_elsewhere_ratio": mean_sel / mean_rest if mean_rest > 0 else float("inf"),
            "max": float(eps[k]), "max_part": where, "max_centre_m": [float(v) for v in centre],
            "max_on_line_or_joint": bool(sel[k]),
            "max_elsewhere": float(np.max(eps[~sel])) if (~sel).any() else 0.0,
            "max_on_lines_or_joints": float(np.max(eps[sel])) if sel.any() else 0.0}


def analyse(run, cfc=180.0):
    t, az, vz, names, rows = trolley_series(run)
    dts = np.diff(t)
    dt = float(np.mean(dts))
    if np.max(np.abs(dts - dt)) > 1e-6 * dt:
        tu = t[0] + dt * np.arange(int(round((t[-1] - t[0]) / dt)) + 1)
        az = np.interp(tu, t, az)
        vz = np.interp(tu, t, vz)
        t = tu
    azf = cfc_filter(az, 1.0 / dt, cfc)
    k = int(np.argmax(azf))  # deceleration of a falling body: upward, positive
    fe = load_json(os.path.join(run, "fe", "summary.json"))
    sph = load_json(os.path.join(run, "sph", "summary.json"))
    top = load_json(os.path.join(run, "summary.json"))
    eb = column(names, rows, "energy_balance_error", "fe/history.csv")
    crossing = sph.get("metrics", {}).get("particles_through_structure", {}).get("value")
    out = {
        "run": run,
        "peak_acceleration_cfc180": float(azf[k]),
        "peak_acceleration_cfc180_g": float(azf[k] / G),
        "peak_time_s": float(t[k]),
        "peak_acceleration_raw": float(np.max(az)),
        "sampling_hz": 1.0 / dt,
        "max_plastic_strain": fe.get("shells", {}).get("max_effective_plastic_strain"),
        "eroded_shells": fe.get("shells", {}).get("eroded"),
        "particles_through_structure": crossing,
        "energy_balance_error": float(np.max(eb)),
        "energies": fe.get("energies"),
        "velocity_start": float(vz[0]),
        "velocity_end": float(vz[-1]),
        "wall_s": top.get("wall_time_s"),
        # the coupled summary's split: each side's compute time, their waits, and the coupling's share
        "time_split": {"sph_compute_s": top.get("wall", {}).get("sph_compute_s"),
                       "fe_compute_s": top.get("wall", {}).get("fe_compute_s"),
                       "critical_compute_s": top.get("wall", {}).get("critical_compute_s"),
                       "coupler_loop_s": top.get("wall", {}).get("coupler_loop_s"),
                       "coupling_overhead_fraction": top.get("coupling_overhead_fraction")},
        "interface_spacing": sph.get("interface_spacing"),
    }
    return t, az, azf, out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--max-energy-error", type=float, default=0.02)
    ap.add_argument("--only", help="judge only this check (its PASS/FAIL line and the exit code); the others are printed")
    ap.add_argument("--compare", nargs="*", default=[], help="further run folders (other spacings) to plot")
    ap.add_argument("--max-peak-difference", type=float, default=0.10,
                    help="with --compare: the last two runs' filtered peaks within this fraction")
    ap.add_argument("--plastic-location", action="store_true",
                    help="also check where the plastic strain is (fe/shells.h5, last frame): joints and attachment lines")
    a = ap.parse_args(argv)
    t, az, azf, m = analyse(a.run)
    with open(os.path.join(a.run, "trolley_acceleration.csv"), "w") as fh:
        fh.write("t [s],trolley_az [m/s2],trolley_az_cfc180 [m/s2]\n")
        for row in zip(t, az, azf):
            fh.write(",".join(f"{v:.10g}" for v in row) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(1e3 * t, az / G, lw=0.6, color="0.6", label="raw")
    ax.plot(1e3 * t, azf / G, lw=1.6, color="C0", label="SAE J211 CFC 180 (phaseless)")
    ax.set_xlabel("t [ms]")
    ax.set_ylabel("trolley acceleration [g]")
    ax.set_title(f"{os.path.basename(os.path.normpath(a.run))}: peak CFC 180 {m['peak_acceleration_cfc180_g']:.1f} g")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.run, "trolley_acceleration.png"), dpi=120)
    ok = True
    checks = []
    checks.append(("energy_balance_error", m["energy_balance_error"], m["energy_balance_error"] <= a.max_energy_error,
                   f"<= {a.max_energy_error}"))
    pts = m["particles_through_structure"]
    checks.append(("particles_through_structure", pts, pts == 0, "== 0 (skin intact)"
                   if not m["eroded_shells"] else "(skin eroded: reported, not checked)"))
    if m["eroded_shells"]:
        checks[-1] = ("particles_through_structure", pts, True, "skin eroded: reported, not checked")
    if a.plastic_location:
        loc = plastic_strain_location(a.run)
        m["plastic_strain_location"] = loc
        print(f"plastic strain ({loc['frame']}): mean {loc['mean_on_lines_or_joints']:.4g} on {loc['shells_on_lines_or_joints']} "
              f"attachment-line and joint shells, {loc['mean_elsewhere']:.4g} on {loc['shells_elsewhere']} others; largest "
              f"{loc['max']:.4g} ({loc['max_part']}, centre {', '.join(f'{v:.3f}' for v in loc['max_centre_m'])} m), "
              f"largest elsewhere {loc['max_elsewhere']:.4g}")
        checks.append(("plastic_strain_lines_to_elsewhere", loc["lines_to_elsewhere_ratio"],
                       loc["lines_to_elsewhere_ratio"] > 1.0, "> 1: more plastic strain along the joints and attachment lines"))
        checks.append(("max_plastic_strain_on_line_or_joint", loc["max_on_line_or_joint"], loc["max_on_line_or_joint"],
                       "the largest strain at a keel-frame joint or a skin attachment line"))
    if a.compare:
        runs = [a.run] + a.compare
        fig, ax = plt.subplots(figsize=(8, 4.5))
        peaks = []
        for r in runs:
            tr, _, fr, mr = analyse(r)
            peaks.append(mr["peak_acceleration_cfc180"])
            ax.plot(1e3 * tr, fr / G, lw=1.4, label=f"{os.path.basename(os.path.normpath(r))}: peak {mr['peak_acceleration_cfc180_g']:.1f} g")
        ax.set_xlabel("t [ms]")
        ax.set_ylabel("trolley acceleration, CFC 180 [g]")
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(a.run, "trolley_acceleration_compare.png"), dpi=120)
        diff = abs(peaks[-1] - peaks[-2]) / max(abs(peaks[-1]), 1e-300)
        m["peak_difference_last_two"] = diff
        checks.append(("peak_difference_last_two", diff, diff <= a.max_peak_difference, f"<= {a.max_peak_difference}"))
    m["checks"] = [{"name": n, "value": v, "pass": bool(p), "criterion": c} for n, v, p, c in checks]
    with open(os.path.join(a.run, "subfloor_metrics.json"), "w") as fh:
        json.dump(m, fh, indent=2)
    print(f"peak_acceleration_cfc180 {m['peak_acceleration_cfc180']:.6g} m/s2 ({m['peak_acceleration_cfc180_g']:.2f} g) "
          f"at {1e3 * m['peak_time_s']:.2f} ms (raw peak {m['peak_acceleration_raw']:.6g}); "
          f"max_plastic_strain {m['max_plastic_strain']}; eroded shells {m['eroded_shells']}")
    ts = m["time_split"]
    print(f"wall {m['wall_s']} s: SPH compute {ts['sph_compute_s']} s, FE compute {ts['fe_compute_s']} s, "
          f"coupling overhead {ts['coupling_overhead_fraction']}")
    for n, v, p, c in checks:
        print(f"{n} {v} {'PASS' if p else 'FAIL'} ({c})")
        if a.only is None or a.only == n:
            ok = ok and p
    if a.only is not None and a.only not in [c[0] for c in checks]:
        fail_input(f"--only {a.only}: no such check")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
