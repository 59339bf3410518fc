#!/usr/bin/python3
"""Render the plots a wavestrike run describes in DIR/summary.json ("plots": file, title, axis labels and
series of x/y values) plus a page of every history.csv column against time.

Usage: /usr/bin/python3 scripts/plot_case.py OUT_DIR
Needs Debian's python3-matplotlib (installed by scripts/install_dependencies.sh).
"""
import csv
import json
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def plot_described(out_dir, summary):
    for p in summary.get("plots", []):
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for s in p["series"]:
            if s.get("style") == "points":
                ax.plot(s["x"], s["y"], "o", ms=3, label=s["label"])
            elif s.get("style") == "dashed":
                ax.plot(s["x"], s["y"], "--", lw=1.0, color="0.45", label=s["label"])
            else:
                ax.plot(s["x"], s["y"], "-", lw=1.5, label=s["label"])
        title = "\n".join(textwrap.fill(line, 90) for line in p.get("title", "").split("\n"))
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(p.get("xlabel", ""))
        ax.set_ylabel(p.get("ylabel", ""))
        ax.grid(True, alpha=0.3)
        if len(p["series"]) > 4:  # many curves: the legend below the axes, where it hides no data
            fig.set_size_inches(7, 5.5)
            ax.legend(fontsize=8, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.14))
        else:
            ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, p["file"]), dpi=120)
        plt.close(fig)


def plot_history(out_dir, summary, name="history.png"):
    path = os.path.join(out_dir, "history.csv")
    if not os.path.exists(path):
        return
    with open(path) as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        return
    header, data = rows[0], [[float(v) for v in r] for r in rows[1:] if r]
    cols = list(zip(*data))
    n = len(header) - 1
    ncol = 2 if n > 1 else 1
    nrow = (n + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(10, 2.6 * nrow), squeeze=False)
    for k in range(n):
        ax = axes[k // ncol][k % ncol]
        ax.plot(cols[0], cols[k + 1], lw=1.2)
        ax.set_xlabel(header[0])
        ax.set_ylabel(header[k + 1])
        ax.grid(True, alpha=0.3)
    for k in range(n, nrow * ncol):
        axes[k // ncol][k % ncol].axis("off")
    fig.suptitle(f"{summary.get('case', '')}: history")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, name), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    out_dir = sys.argv[1]
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    plot_described(out_dir, summary)
    plot_history(out_dir, summary)
    return 0


if __name__ == "__main__":
    sys.exit(main())
