#!/usr/bin/env python3
"""Draws a `wavestrike sweep` result: sweep.csv -> sweep.png.

  /usr/bin/python3 scripts/plot_sweep.py OUT/sweep.csv [--out OUT/sweep.png] [--metric NAME ...]

Left: each chosen metric's error |value - reference| (the column NAME_error, in the metric's unit) against
the run's wall time, log axes, one point per finished run (colour: the first parameter's value; marker:
the others'; filled: the metric passes its tolerance, open: it does not). Right: the stability map, the parameter grid coloured by
the run's status (ok / failed / refused by --check / timeout) with the failure reason abbreviated in the
cell. The parameters come from sweep.json next to the csv (tied keys are one axis, named by the first
key); without it every column before `run` is one parameter.
"""
import argparse
import csv
import json
import os
import re
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.ticker import NullFormatter, ScalarFormatter  # noqa: E402

STATUS_COLOUR = {"ok": "#7fbf7f", "failed": "#e06666", "refused": "#f6b26b", "timeout": "#9fa8da"}


def abbreviate(reason, status):
    """A short cell label for a failure reason (the full text is in sweep.csv)."""
    if status == "ok":
        return "ok"
    r = reason or ""
    rules = [
        (r"key '([^']+)': .*(stability limit|limit)[^0-9]*([0-9.eE+-]+)", lambda m: f"{m.group(1).split('.')[-1]} > {m.group(3).rstrip('.')}"),
        (r"not beyond the peak of the contact force at ([0-9.]+) dp", lambda m: f"gap inside force peak {m.group(1)} dp"),
        (r"key '([^']+)'", lambda m: f"refused: {m.group(1).split('.')[-1]}"),
        (r"density [0-9.eE+-]+ kg/m\^3 outside", lambda m: "density out of band"),
        (r"NaN|infinite", lambda m: "NaN"),
        (r"left the domain", lambda m: "left domain"),
        (r"time step collapsed", lambda m: "dt collapsed"),
        (r"no result within --timeout ([0-9.eE+-]+)", lambda m: f"> {m.group(1)} s"),
        (r"sub-step", lambda m: "FE sub-step > dt_fe"),
    ]
    for pattern, label in rules:
        m = re.search(pattern, r)
        if m:
            return label(m)
    return textwrap.shorten(r, width=28, placeholder="...") or status


def fmt_value(v):
    try:
        x = float(v)
        return f"{x:.3g}"
    except ValueError:
        return v


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--out", help="PNG to write (default: sweep.png next to the csv)")
    ap.add_argument("--metric", action="append", default=[], help="metric to plot (repeatable; default all)")
    a = ap.parse_args()
    out = a.out or os.path.join(os.path.dirname(os.path.abspath(a.csv)), "sweep.png")

    with open(a.csv, newline="") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames
        rows = list(reader)
    if not rows:
        raise SystemExit(f"{a.csv}: no runs")
    meta_path = os.path.join(os.path.dirname(os.path.abspath(a.csv)), "sweep.json")
    if os.path.exists(meta_path):
        with open(meta_path) as f:
            meta = json.load(f)
        params = [p["keys"][0] for p in meta["parameters"]]
        case = os.path.basename(os.path.dirname(meta.get("case", ""))) + "/" + os.path.basename(meta.get("case", ""))
    else:
        params = header[: header.index("run")]
        case = ""
    short = {p: p.split(".")[-1] for p in params}
    metrics = [h[: -len("_error")] for h in header if h.endswith("_error") and h[: -len("_error")] in header]
    if a.metric:
        unknown = [m for m in a.metric if m not in metrics]
        if unknown:
            print(f"plot_sweep: no metric {unknown} in {a.csv} (metrics with a reference: {metrics})")
        metrics = [m for m in a.metric if m in metrics]

    n_left = max(1, len(metrics))
    fig = plt.figure(figsize=(5.2 * n_left + 5.5, 4.6))
    gs = fig.add_gridspec(1, n_left + 1, width_ratios=[1.0] * n_left + [1.05])

    def levels(p):
        seen = []
        for r in rows:
            if r[p] not in seen:
                seen.append(r[p])
        return seen

    for k, m in enumerate(metrics or [None]):
        ax = fig.add_subplot(gs[0, k])
        if m is None:
            ax.text(0.5, 0.5, "no metric with a reference", ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()
            continue
        pts = []
        for r in rows:
            if r["status"] != "ok" or r.get(m + "_error", "") == "":
                continue
            pts.append((float(r["wall_s"]), float(r[m + "_error"]), r.get(m + "_pass", "") == "true", r))
        if not pts:
            ax.text(0.5, 0.5, f"{m}: no finished run", ha="center", va="center", transform=ax.transAxes)
            continue
        positive = [e for _, e, _, _ in pts if e > 0]
        floor = min(positive) / 10 if positive else 1e-12
        # colour: the first parameter's level; marker: the other parameters' combination
        first_levels = levels(params[0])
        other_keys = []
        for _, _, _, r in pts:
            key = tuple(r[p] for p in params[1:])
            if key not in other_keys:
                other_keys.append(key)
        markers = "os^Dv<>PXh*"
        for w, e, ok, r in pts:
            colour = f"C{first_levels.index(r[params[0]]) % 10}"
            marker = markers[other_keys.index(tuple(r[p] for p in params[1:])) % len(markers)]
            ax.scatter([w], [max(e, floor)], s=52, zorder=3, marker=marker, facecolors=colour if ok else "none",
                       edgecolors=colour, linewidths=1.6)
        shown = {r[params[0]] for _, _, _, r in pts}
        handles = [Line2D([], [], ls="", marker="o", color=f"C{i % 10}", label=f"{short[params[0]]} {fmt_value(v)}")
                   for i, v in enumerate(first_levels) if v in shown]
        if params[1:]:
            handles += [Line2D([], [], ls="", marker=markers[i % len(markers)], color="0.3", mfc="none",
                               label=", ".join(f"{short[p]} {fmt_value(v)}" for p, v in zip(params[1:], key)))
                        for i, key in enumerate(other_keys)]
        handles += [Line2D([], [], ls="", marker="o", color="0.3", label="filled: within tolerance"),
                    Line2D([], [], ls="", marker="o", color="0.3", mfc="none", label="open: outside tolerance")]
        walls = [w for w, _, _, _ in pts if w > 0]
        if walls and max(walls) / min(walls) > 20:
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(NullFormatter())
            ax.xaxis.set_major_formatter(ScalarFormatter())
        if positive and max(positive) / min(positive) > 5:
            ax.set_yscale("log")
            ax.yaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel(f"|{m} - reference|")
        ax.set_title(f"{m}: error against wall time", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.margins(x=0.15, y=0.15)
        ax.legend(handles=handles, fontsize=7, loc="best", framealpha=0.85)

    # ---- stability map: x = the first parameter, y = the combinations of the others ----
    ax = fig.add_subplot(gs[0, n_left])

    xs = levels(params[0])
    others = params[1:]
    ys = []
    for r in rows:
        key = tuple(r[p] for p in others)
        if key not in ys:
            ys.append(key)
    for r in rows:
        i = xs.index(r[params[0]])
        j = ys.index(tuple(r[p] for p in others))
        colour = STATUS_COLOUR.get(r["status"], "#cccccc")
        ax.add_patch(plt.Rectangle((i - 0.48, j - 0.48), 0.96, 0.96, facecolor=colour, edgecolor="white"))
        text = abbreviate(r["reason"], r["status"])
        if r["status"] == "ok":
            text = f"ok\n{float(r['wall_s']):.3g} s"
        ax.text(i, j, "\n".join(textwrap.wrap(text, 16)), ha="center", va="center", fontsize=7)
    ax.set_xlim(-0.5, len(xs) - 0.5)
    ax.set_ylim(-0.5, len(ys) - 0.5)
    ax.set_xticks(range(len(xs)))
    ax.set_xticklabels([fmt_value(x) for x in xs])
    ax.set_xlabel(params[0] + ("  (tied keys: see sweep.csv)" if os.path.exists(meta_path) and len(meta["parameters"][0]["keys"]) > 1 else ""))
    ax.set_yticks(range(len(ys)))
    ax.set_yticklabels([", ".join(fmt_value(v) for v in y) for y in ys] if others else [""])
    ax.set_ylabel(", ".join(others) if others else "")
    ax.set_title("stability map: status of each setting", fontsize=10)
    present = sorted({r["status"] for r in rows}, key=lambda s: list(STATUS_COLOUR).index(s) if s in STATUS_COLOUR else 9)
    ax.legend(handles=[Patch(facecolor=STATUS_COLOUR.get(s, "#cccccc"), label=s) for s in present], fontsize=7,
              loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.set_box_aspect(min(1.0, max(0.3, len(ys) / len(xs))))  # a one-parameter sweep is a strip
    fig.suptitle(f"wavestrike sweep {case}".strip(), fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
