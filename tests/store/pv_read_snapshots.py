"""Reads a drumix snapshots.xdmf with ParaView's XDMF readers, without rendering (no X needed).

Run: pvpython pv_read_snapshots.py FILE.xdmf   (snapshots.xdmf or walls.xdmf)
Prints, for each reader, one line per time step:
  frame READER INDEX TIME POINTS CELLS ARRAY,ARRAY,...   (cells:ARRAY,... without point arrays)
and first "timesteps READER COUNT". snapshot_series_test parses this output.
"""
import os
import sys

import paraview.simple as pvs

path = os.path.abspath(sys.argv[1])  # Xdmf3Reader* mis-resolve HDF paths of bare relative names

readers = {
    # The Xdmf2 reader takes FileNames, the Xdmf3 ones FileName.
    "XDMFReader": lambda: pvs.XDMFReader(FileNames=[path]),
    "Xdmf3ReaderS": lambda: pvs.Xdmf3ReaderS(FileName=[path]),
}
for name, make in readers.items():
    reader = make()
    times = reader.TimestepValues
    times = list(times) if hasattr(times, "__len__") else [times]
    print("timesteps", name, len(times))
    for index, time in enumerate(times):
        reader.UpdatePipeline(time)
        info = reader.GetDataInformation()
        # Beads carry point arrays; the walls' mesh (walls.xdmf) only cell arrays.
        arrays = ",".join(sorted(reader.PointData.keys())) or (
            "cells:" + ",".join(sorted(reader.CellData.keys())))
        print("frame", name, index, repr(float(time)), info.GetNumberOfPoints(),
              info.GetNumberOfCells(), arrays)
    pvs.Delete(reader)
sys.stdout.flush()
