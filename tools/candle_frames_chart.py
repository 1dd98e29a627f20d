#!/usr/bin/python3
"""Four frames of the 2D candle run (out/candle, examples/scenes/candle.yaml) coloured by elastic weight.

usage: candle_frames_chart.py OUT.png   (run from the repository root after `usph run examples/scenes/candle.yaml`)
"""
import glob, sys
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
import matplotlib; matplotlib.use('Agg')
import matplotlib.pyplot as plt
files = sorted(glob.glob('out/candle/frame_*.vtp'))
picks = [0, 25, 40, 150]
fig, axes = plt.subplots(1, len(picks), figsize=(12, 4.2), sharey=True)
for ax, k in zip(axes, picks):
    r = vtkXMLPolyDataReader(); r.SetFileName(files[k]); r.Update(); d = r.GetOutput(); pd = d.GetPointData()
    T = pd.GetArray('temperature'); s = pd.GetArray('set_index'); we = pd.GetArray('weight.elastic')
    xs, ys, cs, ox, oy = [], [], [], [], []
    for i in range(d.GetNumberOfPoints()):
        x, y, _ = d.GetPoint(i)
        if s.GetValue(i) == 0:
            xs.append(x * 100); ys.append(y * 100); cs.append(we.GetValue(i))
        else:
            ox.append(x * 100); oy.append(y * 100)
    ax.scatter(ox, oy, s=2, c='0.75')
    sc = ax.scatter(xs, ys, s=4, c=cs, cmap='coolwarm_r', vmin=0, vmax=1)
    ax.set_xlim(-6, 6); ax.set_ylim(-0.5, 11.5); ax.set_aspect('equal'); ax.set_title('t = %.1f s' % (k * 0.04))
    ax.set_xlabel('x (cm)')
axes[0].set_ylabel('y (cm)')
fig.colorbar(sc, ax=axes, label='elastic weight (1 solid, 0 molten)', shrink=0.8)
fig.savefig(sys.argv[1], dpi=110)
