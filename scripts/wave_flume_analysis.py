#!/usr/bin/python3
"""Regular waves in a flume against theory (issue 13): wave height, period, wavelength, height decay,
reflection coefficient and the free second harmonic, from the wave gauges of a wavestrike-sph run.

Usage: /usr/bin/python3 scripts/wave_flume_analysis.py CASE.yaml RUN_DIR [--gauges a,b,c] [--json OUT]

The case names the paddle (`motions:` with `type: piston_wave, wave: regular`) and the gauges
(`probes:` of type wave_gauge, x = position[0], distance from the paddle's rest face at x = 0).
The reference is linear theory (FORMULAS.md 7.1) for the period and the wavelength, the target H for the
height (a second-order Stokes wave keeps H crest to trough), and zero for the decay and the reflection.

Each gauge is read over its steady window: from the moment the ramped wave front has passed it
(ramp + x / c_g + 2 T) to the end of the run, trimmed to whole periods. Figures:
  wave_height_error   mean zero-up-crossing height at the gauges 2-4 L from the paddle, relative to H
  period_error        mean zero-up-crossing period there, relative to T
  wavelength_error    2 pi / k from the first harmonic's phase between the two closest gauges, relative to L
  height_decay        1 - H(last gauge) / H(first gauge), over the distance between them (in L, printed)
  reflection_coefficient  Goda & Suzuki (1976) two-gauge separation of incident and reflected first harmonic
  second_harmonic_free_over_bound  the same separation at 2 w into the bound (2k) and the free (k(2w)) part
Writes RUN_DIR/wave_flume.json (the figures) and RUN_DIR/wave_flume.png (gauges against the target wave).
"""
import argparse
import json
import math
import os
import sys

import numpy as np
import yaml

from figure_checks import check_requirements

def wave_number(omega, depth, g):
    k = max(omega * omega / g, omega / math.sqrt(g * depth))
    for _ in range(100):
        th = math.tanh(k * depth)
        f = g * k * th - omega * omega
        df = g * th + g * k * depth * (1 - th * th)
        dk = f / df
        k -= dk
        if abs(dk) < 1e-14 * k:
            break
    return k


def read_history(path):
    with open(path) as f:
        header = [h.split(" [")[0] for h in f.readline().strip().split(",")]
    data = np.genfromtxt(path, delimiter=",", skip_header=1)
    return {name: data[:, i] for i, name in enumerate(header)}


def zero_up_crossings(t, eta):
    """Times of the zero up-crossings (linear interpolation) and the heights of the waves between them."""
    eta = eta - np.mean(eta)
    idx = np.where((eta[:-1] < 0) & (eta[1:] >= 0))[0]
    times = t[idx] - eta[idx] * (t[idx + 1] - t[idx]) / (eta[idx + 1] - eta[idx])
    heights = [eta[a:b + 1].max() - eta[a:b + 1].min() for a, b in zip(idx[:-1], idx[1:])]
    return times, np.array(heights)


def harmonic(t, eta, omega):
    """Complex amplitude Z of eta = Re[Z e^{-i w t}] over the window (least squares over whole periods)."""
    c = np.cos(omega * t)
    s = np.sin(omega * t)
    a = 2 * np.mean(eta * c)
    b = 2 * np.mean(eta * s)
    # eta = a cos wt + b sin wt = Re[(a + i b) e^{-i w t}]
    return complex(a, b)


def separate(z1, z2, x1, x2, k_a, k_b):
    """Solve Z(x) = A e^{i k_a x} + B e^{i k_b x} from two gauges: (|A|, |B|)."""
    m = np.array([[np.exp(1j * k_a * x1), np.exp(1j * k_b * x1)], [np.exp(1j * k_a * x2), np.exp(1j * k_b * x2)]])
    a, b = np.linalg.solve(m, np.array([z1, z2]))
    return abs(a), abs(b)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case")
    ap.add_argument("run_dir")
    ap.add_argument("--json", help="write the figures here too")
    ap.add_argument("--no-plot", action="store_true")
    ap.add_argument("--require", action="append", default=[], metavar="FIGURE:LIMIT",
                    help="exit 1 unless |FIGURE| <= LIMIT (repeatable), e.g. period_error:0.01")
    args = ap.parse_args()

    with open(args.case) as f:
        case = yaml.safe_load(f)
    g = math.sqrt(sum(x * x for x in case["fluid"]["gravity"]))
    paddle = [m for m in case.get("motions", {}).values() if m.get("type") == "piston_wave" and m.get("wave") == "regular"]
    if len(paddle) != 1:
        sys.exit(f"{args.case}: expected one regular piston_wave motion, found {len(paddle)}")
    p = paddle[0]
    H, T, h = float(p["height"]), float(p["period"]), float(p["depth"])
    ramp = float(p.get("ramp", 2 * T))
    omega = 2 * math.pi / T
    k = wave_number(omega, h, g)
    L = 2 * math.pi / k
    cg = 0.5 * omega / k * (1 + 2 * k * h / math.sinh(2 * k * h))
    k2_free = wave_number(2 * omega, h, g)
    gauges = [(q["name"], float(q["position"][0])) for q in case.get("probes", []) if q.get("type") == "wave_gauge"]
    if len(gauges) < 2:
        sys.exit(f"{args.case}: needs at least two wave gauges")
    hist = read_history(os.path.join(args.run_dir, "history.csv"))
    t = hist["t"]
    t_end = t[-1]

    rows = []
    for name, x in gauges:
        t0 = ramp + x / cg + 2 * T
        n_per = math.floor((t_end - t0) / T)
        if n_per < 1:
            print(f"gauge {name} at x = {x} m: the steady wave has not reached it before t = {t_end} s", file=sys.stderr)
            continue
        t1 = t0 + n_per * T
        sel = (t >= t0) & (t <= t1)
        eta = hist[name][sel]
        ts = t[sel]
        ok = np.isfinite(eta)
        ts, eta = ts[ok], eta[ok]
        crossings, heights = zero_up_crossings(ts, eta)
        rows.append({
            "gauge": name, "x_m": x, "x_over_L": x / L, "window_s": [t0, t1], "periods": n_per,
            "height_m": float(np.mean(heights)) if len(heights) else float("nan"),
            "period_s": float(np.mean(np.diff(crossings))) if len(crossings) > 1 else float("nan"),
            "z1": harmonic(ts, eta - eta.mean(), omega), "z2": harmonic(ts, eta - eta.mean(), 2 * omega),
        })
    if len(rows) < 2:
        sys.exit("fewer than two gauges have a steady window: run longer")

    in_range = [r for r in rows if 2 - 1e-9 <= r["x_over_L"] <= 4 + 1e-9] or rows
    height = float(np.mean([r["height_m"] for r in in_range]))
    period = float(np.mean([r["period_s"] for r in in_range]))
    # The wavelength from the first harmonic's phase over the widest pair of gauges 2-4 L from the paddle:
    # the phase difference modulo 2 pi, plus the whole turns that bring it nearest to theory's k dx (an
    # error below half a wavelength over the pair is found as it is). A wide pair divides the phase error
    # that a small reflected wave adds (up to Kr radians) by many radians of travel.
    by_x = sorted(in_range if len(in_range) >= 2 else rows, key=lambda r: r["x_m"])
    ga, gb = by_x[0], by_x[-1]
    dx = gb["x_m"] - ga["x_m"]
    dphi = float(np.angle(gb["z1"] / ga["z1"]))
    dphi += 2 * math.pi * round((k * dx - dphi) / (2 * math.pi))
    wavelength = 2 * math.pi * dx / dphi
    # Reflection (and the second harmonic's bound and free parts) from the two closest gauges: their
    # spacing keeps sin(k dx) away from 0 (a quarter wavelength: sin = 1).
    pairs = sorted(((abs(b["x_m"] - a["x_m"]), a, b) for i, a in enumerate(rows) for b in rows[i + 1:]), key=lambda q: q[0])
    _, ra, rb = pairs[0]
    inc, ref = separate(ra["z1"], rb["z1"], ra["x_m"], rb["x_m"], k, -k)
    bound, free = separate(ra["z2"], rb["z2"], ra["x_m"], rb["x_m"], 2 * k, k2_free)
    first, last = rows[0], rows[-1]
    figures = {
        "wave_height_error": height / H - 1,
        "period_error": period / T - 1,
        "wavelength_error": wavelength / L - 1,
        "height_decay": 1 - last["height_m"] / first["height_m"],
        "height_decay_over_wavelengths": (last["x_m"] - first["x_m"]) / L,
        "reflection_coefficient": ref / inc,
        "second_harmonic_free_over_bound": free / bound if bound > 0 else float("nan"),
        "theory": {"H_m": H, "T_s": T, "h_m": h, "L_m": L, "kh": k * h, "c_g_m_s": cg,
                   "stokes_second_harmonic_m": H * H * k / 16 * math.cosh(k * h) * (2 + math.cosh(2 * k * h)) / math.sinh(k * h) ** 3},
        "measured": {"height_m": height, "period_s": period, "wavelength_m": wavelength,
                     "pair_for_wavelength": [ga["gauge"], gb["gauge"]],
                     "pair_for_reflection": [ra["gauge"], rb["gauge"]],
                     "second_harmonic_bound_m": bound, "second_harmonic_free_m": free},
        "gauges": [{k2: v for k2, v in r.items() if k2 not in ("z1", "z2")} |
                   {"first_harmonic_m": abs(r["z1"]), "second_harmonic_m": abs(r["z2"])} for r in rows],
    }
    out = os.path.join(args.run_dir, "wave_flume.json")
    with open(out, "w") as f:
        json.dump(figures, f, indent=2)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=2)
    print(f"theory: H = {H} m, T = {T} s, L = {L:.4f} m (kh = {k*h:.4f}), c_g = {cg:.4f} m/s")
    for r in rows:
        print(f"  {r['gauge']:>10s} x = {r['x_m']:.3f} m ({r['x_over_L']:.2f} L): H = {r['height_m']:.5f} m, "
              f"T = {r['period_s']:.4f} s over {r['periods']} periods; |eta_1| = {abs(r['z1']):.5f}, |eta_2| = {abs(r['z2']):.6f} m")
    for key in ("wave_height_error", "period_error", "wavelength_error", "height_decay", "reflection_coefficient",
                "second_harmonic_free_over_bound"):
        print(f"{key} = {figures[key]:+.4f}")

    failed = check_requirements(figures, args.require)

    if not args.no_plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(len(rows), 1, figsize=(9, 2.0 * len(rows)), sharex=True)
        axes = np.atleast_1d(axes)
        for ax, (name, x) in zip(axes, [(r["gauge"], r["x_m"]) for r in rows]):
            ax.plot(t, hist[name], lw=0.8, label=f"SPH {name} (x = {x:.2f} m)")
            ax.axhline(H / 2, color="k", lw=0.5, ls="--")
            ax.axhline(-H / 2, color="k", lw=0.5, ls="--", label="target +-H/2")
            ax.set_ylabel("eta [m]")
            ax.legend(loc="upper left", fontsize=7)
        axes[-1].set_xlabel("t [s]")
        fig.suptitle(f"{case.get('name', '')}: H error {figures['wave_height_error']:+.1%}, "
                     f"decay {figures['height_decay']:.1%} over {figures['height_decay_over_wavelengths']:.1f} L, "
                     f"Kr {figures['reflection_coefficient']:.3f}", fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(args.run_dir, "wave_flume.png"), dpi=120)
    if failed:
        sys.exit(1)


if __name__ == "__main__":
    main()
