#!/usr/bin/python3
"""Reads a .vtu with VTK (python3-vtk9) and prints what tests/tools/analysis.sh checks, one
`key value` per line: counts, then arrays as comma-separated values (nan printed as nan)."""
import sys

from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

reader = vtkXMLUnstructuredGridReader()
reader.SetFileName(sys.argv[1])
reader.Update()
grid = reader.GetOutput()
print("points", grid.GetNumberOfPoints())
print("cells", grid.GetNumberOfCells())
print("lines", sum(1 for c in range(grid.GetNumberOfCells()) if grid.GetCellType(c) == 3))
print("line0", ",".join(str(grid.GetCell(grid.GetNumberOfPoints()).GetPointId(k)) for k in range(2)))
for data in (grid.GetPointData(), grid.GetCellData()):
    for a in range(data.GetNumberOfArrays()):
        arr = data.GetArray(a)
        vals = [arr.GetComponent(t, c) for t in range(arr.GetNumberOfTuples()) for c in range(arr.GetNumberOfComponents())]
        print(arr.GetName(), ",".join("%.6g" % v for v in vals))
