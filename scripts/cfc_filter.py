#!/usr/bin/python3
"""SAE J211-1 channel frequency class (CFC) filter of a history column, phaseless, as J211 defines it.

J211-1 (Appendix C) defines the digital CFC filter as a 2-pole Butterworth low-pass run forward and then
backward over the record (so the phase cancels, "phaseless", and the gain is that of one pass squared),
designed with the bilinear transform pre-warped at

    f_design = 2.0775 * CFC                                                       (J211-1, C.1)

so that the 4-pole phaseless response |H(f)|^2 = 1 / (1 + (tan(pi f / fs) / tan(pi f_design / fs))^4)
is 3 dB down (1/sqrt 2) at f_N = 1.6667 * CFC: 300 Hz for CFC 180 (J211-1 Table 1). scipy's butter(2,
f_design, fs=fs) is that pre-warped bilinear design and filtfilt the forward-backward pass (its default
odd-extension padding stands in for J211's pre-event data).

Usage:
  /usr/bin/python3 scripts/cfc_filter.py HISTORY.csv --column NAME [--time t] [--cfc 180]
                   [--out FILTERED.csv] [--png FILTERED.png]
writes a CSV of t, NAME (raw) and NAME_cfcCFC (filtered) and a PNG of both. The samples must be at a
constant interval (J211 filters a sampled record); a history at varying steps is resampled linearly on
its mean interval first, and the script says so.
"""
import argparse
import csv
import sys

import numpy as np
from scipy.signal import butter, filtfilt


def design(cfc, fs):
    """The 2-pole Butterworth of J211-1 (b, a) for one pass at sampling rate fs [Hz]."""
    f_design = 2.0775 * cfc
    if not f_design < 0.5 * fs:
        raise ValueError(f"CFC {cfc:g}: the design frequency {f_design:g} Hz is above the Nyquist frequency "
                         f"{0.5 * fs:g} Hz of the record (sample at least {2 * f_design:g} Hz; J211 asks 10 x CFC)")
    return butter(2, f_design, btype="low", fs=fs)


def cfc_filter(y, fs, cfc=180.0):
    """J211-1 phaseless CFC filter of the uniformly sampled record y at fs [Hz]."""
    b, a = design(cfc, fs)
    return filtfilt(b, a, np.asarray(y, dtype=float))


def phaseless_gain(f, fs, cfc=180.0):
    """Closed form of the filter's gain at f [Hz]: two passes of the pre-warped Butterworth."""
    ratio = np.tan(np.pi * np.asarray(f) / fs) / np.tan(np.pi * 2.0775 * cfc / fs)
    return 1.0 / (1.0 + ratio ** 4)


def read_history(path):
    with open(path, newline="") as fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].startswith("#")]
    header = rows[0]
    names = [h.split(" [")[0].strip() for h in header]  # "t [s]" -> "t"
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return header, names, data


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("history")
    ap.add_argument("--column", required=True, help="the column to filter (its name without the unit)")
    ap.add_argument("--time", default="t", help="the time column [s] (default t)")
    ap.add_argument("--cfc", type=float, default=180.0, help="channel frequency class (default 180)")
    ap.add_argument("--out", help="CSV to write (default HISTORY without .csv + _cfcCFC.csv)")
    ap.add_argument("--png", help="PNG to write (default beside the CSV)")
    a = ap.parse_args(argv)
    header, names, data = read_history(a.history)
    for key in (a.time, a.column):
        if key not in names:
            print(f"{a.history}: no column '{key}' (columns: {', '.join(names)})", file=sys.stderr)
            return 2
    t = data[:, names.index(a.time)]
    y = data[:, names.index(a.column)]
    ok = np.isfinite(t) & np.isfinite(y)
    t, y = t[ok], y[ok]
    if len(t) < 16:
        print(f"{a.history}: {len(t)} finite samples of '{a.column}': too few to filter", file=sys.stderr)
        return 2
    dts = np.diff(t)
    dt = float(np.mean(dts))
    if np.max(np.abs(dts - dt)) > 1e-6 * dt:
        print(f"note: '{a.time}' is not uniformly sampled (steps {dts.min():.3g}-{dts.max():.3g} s): "
              f"resampled linearly at the mean interval {dt:.3g} s before filtering", file=sys.stderr)
        tu = t[0] + dt * np.arange(int(round((t[-1] - t[0]) / dt)) + 1)
        y = np.interp(tu, t, y)
        t = tu
    fs = 1.0 / dt
    try:
        yf = cfc_filter(y, fs, a.cfc)
    except ValueError as e:
        print(f"{a.history}: {e}", file=sys.stderr)
        return 2
    unit = header[names.index(a.column)][len(a.column):].strip()
    tag = f"cfc{a.cfc:g}"
    out = a.out or (a.history[:-4] if a.history.endswith(".csv") else a.history) + f"_{a.column}_{tag}.csv"
    with open(out, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["t [s]", f"{a.column} {unit}".strip(), f"{a.column}_{tag} {unit}".strip()])
        for row in zip(t, y, yf):
            w.writerow([f"{v:.10g}" for v in row])
    png = a.png or out[:-4] + ".png"
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, y, lw=0.7, color="0.6", label=f"{a.column} raw")
    ax.plot(t, yf, lw=1.5, color="C0", label=f"{a.column} SAE J211 CFC {a.cfc:g} (phaseless, -3 dB at {1.6667 * a.cfc:.0f} Hz)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"{a.column} {unit}".strip())
    ax.set_title(f"{a.history}: {a.column}, raw and CFC {a.cfc:g} filtered (fs = {fs:.4g} Hz)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print(f"wrote {out} and {png} (fs = {fs:.6g} Hz, {len(t)} samples, peak raw {np.max(np.abs(y)):.6g}, "
          f"filtered {np.max(np.abs(yf)):.6g})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
