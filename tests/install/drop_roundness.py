"""Prints how round a 2D particle drop is in each frame of a usph run, with VTK's own reader.

Usage: /usr/bin/python3 drop_roundness.py RUN_DIR SPACING   (exit 77 when vtk is missing)
Per frame: "frame N roundness R", R = the farthest particle centre from the centre of mass over the radius of the
disc of the drop's area less half a spacing (N d^2 = pi (rho + d/2)^2): 1.25 for a square's corner, 1 for a disc.
Last line: "one_spacing B", B = 1 + d / rho, the roundness of a disc whose edge is one spacing out: a drop of
particles cannot be told from a disc closer than that.
"""
import glob
import math
import sys

try:
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
except ImportError as e:
    print(f"{sys.executable} cannot import vtk ({e}); install python3-vtk9")
    sys.exit(77)


def main(run_dir, spacing):
    frames = sorted(glob.glob(run_dir + "/frame_*.vtp"))
    if not frames:
        print(f"error: no frame_*.vtp in {run_dir}")
        return 1
    for name in frames:
        reader = vtkXMLPolyDataReader()
        reader.SetFileName(name)
        reader.Update()
        points = reader.GetOutput().GetPoints()
        n = points.GetNumberOfPoints()
        xy = [points.GetPoint(i)[:2] for i in range(n)]
        cx = sum(p[0] for p in xy) / n
        cy = sum(p[1] for p in xy) / n
        farthest = max(math.hypot(p[0] - cx, p[1] - cy) for p in xy)
        disc = math.sqrt(n * spacing * spacing / math.pi) - 0.5 * spacing
        print(f"frame {name[-9:-4]} roundness {farthest / disc:.4f}")
    print(f"one_spacing {1 + spacing / disc:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], float(sys.argv[2])))
