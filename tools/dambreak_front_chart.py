#!/usr/bin/python3
"""Chart of the 2D dam break's surge front Z = x/a against T = t sqrt(2 g / a): the tracks that
tests/validation/test_dambreak writes (dambreak_front_a<N>.csv, one per resolution), or the stats.csv of a
`usph run` of examples/scenes/dambreak2d.yaml (a = 1 m, set 'column'), against both of Martin & Moyce's (1952)
series for n^2 = 2 from ../shared/refdata. A track that carries its fitted release delay (a "# release_delay: dT"
line, written by the test) is drawn twice: dashed as run, solid shifted by dT (the run at T - dT against the
experiment at T). Writes OUT (.png or .svg) whole or not at all.

usage: dambreak_front_chart.py OUT [LABEL=]TRACK.csv [[LABEL=]TRACK.csv ...]
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REFDATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "refdata")
SERIES = [("martin_moyce_1952_front_n2_2_a2.25in.csv", "Martin & Moyce, a = 2.25 in", "o"),
          ("martin_moyce_1952_front_n2_2_a1.125in.csv", "Martin & Moyce, a = 1.125 in", "s")]


def release_delay(path):
    """The dT of a "# release_delay: dT" comment line, or None."""
    with open(path) as f:
        for line in f:
            if line.startswith("# release_delay:"):
                return float(line.split(":")[1].split()[0])
    return None


def read(path):
    """(T, Z) rows of a CSV with '#' comment lines and a header."""
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip() or not (line[0].isdigit() or line[0] == "-"):
                continue
            t, z = line.split(",")[:2]
            rows.append((float(t), float(z)))
    return rows


def read_stats(path, a=1.0, g=9.81):
    """(T, Z) of the set 'column' in a usph stats.csv."""
    with open(path, newline="") as f:
        return [(float(r["time"]) * math.sqrt(2 * g / a), float(r["max_x"]) / a)
                for r in csv.DictReader(f) if r["set"] == "column"]


def track(arg):
    """(label, rows, release delay or None) of a [LABEL=]PATH argument."""
    label, _, path = arg.rpartition("=")
    try:
        with open(path) as f:
            first = f.readline()
        stats = first.startswith("time,")
        rows = read_stats(path) if stats else read(path)
        delay = None if stats else release_delay(path)
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"dambreak_front_chart.py: error: cannot read the track {path}: {e!r}")
    if not label:
        name = os.path.basename(path).removeprefix("dambreak_front_").removesuffix(".csv")
        solver, _, cells = name.rpartition("_")
        label = f"{solver + ', ' if solver else ''}{cells.replace('a', 'd = a/', 1)}"
    return label, rows, delay


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__.strip())
    out, tracks = argv[1], argv[2:]
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for arg in tracks:
        label, rows, delay = track(arg)
        rows = [(t, z) for t, z in rows if t <= 3.0 + 1e-9]
        if delay is None:
            ax.plot([t for t, _ in rows], [z for _, z in rows], label=f"usph, {label}")
            continue
        line, = ax.plot([t for t, _ in rows], [z for _, z in rows], "--", linewidth=1, label=f"usph, {label}, as run")
        ax.plot([t + delay for t, _ in rows], [z for _, z in rows], color=line.get_color(),
                label=f"usph, {label}, shifted by dT = {delay:.3f}")
    for file, label, marker in SERIES:
        try:
            rows = [(t, z) for t, z in read(os.path.join(REFDATA, file)) if t <= 3.2]
        except OSError as e:
            sys.exit(f"dambreak_front_chart.py: error: cannot read the reference data ({e}); it is expected in "
                     f"../shared/refdata beside the checkout")
        ax.plot([t for t, _ in rows], [z for _, z in rows], marker, color="black", fillstyle="none", label=label)
    ax.set_xlabel("T = t sqrt(2g/a)")
    ax.set_ylabel("Z = x/a (surge front)")
    ax.set_xlim(0, 3.05)
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title("2D dam break: surge front (dashed as run, solid shifted by the fitted release delay)", fontsize=10)
    fig.tight_layout()
    base, ext = os.path.splitext(out)
    tmp = f"{base}.tmp{ext}"
    fig.savefig(tmp)
    os.replace(tmp, out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(sys.argv)
