#!/usr/bin/python3
"""Charts for `usph study`: error against wall time with the Pareto front (mode pareto), or a stability map of
two swept settings (mode stability_map). Writes PNG and SVG next to results.csv.

usage: study_charts.py RESULTS.csv OUT_DIR pareto|stability_map NAME
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    settings = header[1:header.index("status")]
    out = []
    for r in data:
        d = dict(zip(header, r))
        d["error"] = float(d["error"]) if d["error"] not in ("", "nan") else math.nan
        d["wall_s"] = float(d["wall_s"])
        out.append(d)
    return settings, out


def label(d, settings):
    return ", ".join(f"{s}={d[s]}" for s in settings)


def pareto(settings, rows, name, out):
    fig, ax = plt.subplots(figsize=(8, 5.5))
    ok = [d for d in rows if d["status"] != "unstable" and math.isfinite(d["error"])]
    for d in ok:
        ax.scatter(d["wall_s"], d["error"], color="tab:blue" if d["status"] == "stable" else "tab:orange", zorder=3)
        ax.annotate(label(d, settings), (d["wall_s"], d["error"]), fontsize=7, xytext=(4, 3),
                    textcoords="offset points")
    # Pareto front: no other run is both faster and more accurate.
    front, best = [], math.inf
    for d in sorted(ok, key=lambda d: d["wall_s"]):
        if d["error"] < best:
            front.append(d)
            best = d["error"]
    if front:
        ax.plot([d["wall_s"] for d in front], [d["error"] for d in front], "-o", color="tab:red", zorder=2,
                label="Pareto front", markerfacecolor="none", markersize=11)
    bad = [d for d in rows if d["status"] == "unstable"]
    ax.set_xscale("log")
    ax.set_xlabel("wall time per run (s)")
    ax.set_ylabel("error against the reference")
    ax.set_title(f"{name}: error against wall time" + (f" ({len(bad)} unstable runs not shown)" if bad else ""))
    ax.grid(True, which="both", alpha=0.3)
    if front:
        ax.legend()
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(f"{out}/{name}_pareto.{ext}")


def axis_order(values):
    """Numbers in numeric order (5.0e5 before 2.0e6), then words in text order."""
    def key(v):
        try:
            return (0, float(v), "")
        except ValueError:
            return (1, 0.0, v)
    return sorted(values, key=key)


def stability(settings, rows, name, out):
    sx, sy = settings[0], settings[1]
    xs = axis_order({d[sx] for d in rows})
    ys = axis_order({d[sy] for d in rows})
    style = {"stable": ("o", "tab:green"), "inaccurate": ("s", "tab:orange"), "unstable": ("X", "tab:red")}
    fig, ax = plt.subplots(figsize=(7, 5.5))
    seen = set()
    for d in rows:
        m, c = style.get(d["status"], ("?", "black"))
        ax.scatter(xs.index(d[sx]), ys.index(d[sy]), marker=m, color=c, s=260,
                   label=d["status"] if d["status"] not in seen else None)
        seen.add(d["status"])
        if math.isfinite(d["error"]):
            ax.annotate(f"{d['error']:.3g}", (xs.index(d[sx]), ys.index(d[sy])), fontsize=8, xytext=(10, 8),
                        textcoords="offset points")
    ax.set_xticks(range(len(xs)), xs)
    ax.set_yticks(range(len(ys)), ys)
    ax.set_xlabel(sx)
    ax.set_ylabel(sy)
    ax.set_title(f"{name}: stability map (numbers: error)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.margins(0.2)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(f"{out}/{name}_stability.{ext}")


def main():
    if len(sys.argv) != 5:
        print(__doc__, file=sys.stderr)
        return 2
    settings, rows = load(sys.argv[1])
    (pareto if sys.argv[3] == "pareto" else stability)(settings, rows, sys.argv[4], sys.argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main())
