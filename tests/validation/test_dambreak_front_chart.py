#!/usr/bin/python3
"""tools/dambreak_front_chart.py draws a test track and a usph stats.csv against both Martin & Moyce series into a
valid PNG; without arguments it exits non-zero with its usage, and a missing track is an error naming the file."""
import os
import subprocess
import sys
import tempfile

TOOL = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "dambreak_front_chart.py")

with tempfile.TemporaryDirectory() as tmp:
    track = os.path.join(tmp, "dambreak_front_a25.csv")
    with open(track, "w") as f:
        f.write("# test track\n# release_delay: 0.1500 (fitted)\nT,Z\n0.0,0.98\n1.0,1.5\n2.0,2.4\n")
    stats = os.path.join(tmp, "stats.csv")
    with open(stats, "w") as f:
        f.write("time,set,count,min_x,min_y,min_z,max_x\n0,column,1,0,0,,0.98\n0.2,column,1,0,0,,1.4\n"
                "0.2,tank,1,0,0,,8\n")
    out = os.path.join(tmp, "front.png")
    subprocess.run([sys.executable, TOOL, out, track, f"d = a/50={stats}"], check=True)
    with open(out, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n", "not a PNG"
    assert not any(name.endswith(".tmp.png") for name in os.listdir(tmp)), "temporary file left behind"
    usage = subprocess.run([sys.executable, TOOL], capture_output=True, text=True)
    assert usage.returncode != 0 and "usage: dambreak_front_chart.py" in usage.stderr, usage
    missing = os.path.join(tmp, "missing.csv")
    bad = subprocess.run([sys.executable, TOOL, os.path.join(tmp, "x.png"), missing], capture_output=True, text=True)
    assert bad.returncode != 0 and f"error: cannot read the track {missing}" in bad.stderr, bad
    assert not os.path.exists(os.path.join(tmp, "x.png")), "a chart was written from a missing track"
print("dambreak_front_chart: PNG written, usage on no arguments, missing track named")
