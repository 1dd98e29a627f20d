#!/usr/bin/python3
"""Six frames of the 2D ducky run (out/ducky, examples/scenes/ducky.yaml): the resin coloured by its elastic weight
(orange liquid, dark red cast), the water blue, the mould, funnel and tank grey.

usage: ducky_frames_chart.py OUT.png   (run from the repository root after `usph run examples/scenes/ducky.yaml`)
"""
import glob, sys
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
from vtkmodules.util.numpy_support import vtk_to_numpy
import matplotlib; matplotlib.use('Agg')
import matplotlib.pyplot as plt
from matplotlib.colors import LinearSegmentedColormap

files = sorted(glob.glob('out/ducky/frame_*.vtp'))
fps = 25
times = [0.0, 0.4, 1.2, 2.3, 3.5, 6.5]
resin_map = LinearSegmentedColormap.from_list('resin', ['#f5a623', '#9b1111'])
fig, axes = plt.subplots(1, len(times), figsize=(15, 3.6), sharey=True)
for ax, t in zip(axes, times):
    r = vtkXMLPolyDataReader(); r.SetFileName(files[min(len(files) - 1, round(t * fps))]); r.Update()
    d = r.GetOutput(); pd = d.GetPointData()
    x = vtk_to_numpy(d.GetPoints().GetData())
    s = vtk_to_numpy(pd.GetArray('set_index'))
    we = vtk_to_numpy(pd.GetArray('weight.elastic'))
    resin, water = s == 0, s == 8  # the scene's set order: resin first, water ninth
    solid = ~resin & ~water
    ax.scatter(x[solid, 0], x[solid, 1], s=0.6, c='#9a9a9a', linewidths=0)
    ax.scatter(x[water, 0], x[water, 1], s=0.6, c='#4a90d9', linewidths=0)
    ax.scatter(x[resin, 0], x[resin, 1], s=1.6, c=we[resin], cmap=resin_map, vmin=0, vmax=1, linewidths=0)
    ax.set_title('t = %.1f s' % t)
    ax.set_aspect('equal'); ax.set_xlim(-0.62, 0.62); ax.set_ylim(-0.02, 1.5)
    ax.set_xlabel('x (m)')
axes[0].set_ylabel('y (m)')
fig.suptitle('ducky.yaml (2D): poured, cast, released, floating, melted (resin coloured by elastic weight)')
fig.tight_layout()
fig.savefig(sys.argv[1], dpi=110)
