#!/usr/bin/python3
"""Reads a Wavefront OBJ with VTK's own reader and prints: points triangles volume area open_edges.

open_edges counts boundary and non-manifold edges (vtkFeatureEdges): 0 for a closed surface.
Run with Debian's /usr/bin/python3 (python3-vtk9)."""
import sys

import vtk


def main(path):
    reader = vtk.vtkOBJReader()
    reader.SetFileName(path)
    reader.Update()
    mesh = reader.GetOutput()
    if mesh.GetNumberOfCells() == 0:
        print("no cells in", path, file=sys.stderr)
        return 1
    triangles = vtk.vtkTriangleFilter()
    triangles.SetInputData(mesh)
    triangles.Update()
    mass = vtk.vtkMassProperties()
    mass.SetInputData(triangles.GetOutput())
    mass.Update()
    edges = vtk.vtkFeatureEdges()
    edges.SetInputData(triangles.GetOutput())
    edges.BoundaryEdgesOn()
    edges.NonManifoldEdgesOn()
    edges.FeatureEdgesOff()
    edges.ManifoldEdgesOff()
    edges.Update()
    print(mesh.GetNumberOfPoints(), triangles.GetOutput().GetNumberOfCells(), repr(mass.GetVolume()),
          repr(mass.GetSurfaceArea()), edges.GetOutput().GetNumberOfCells())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
