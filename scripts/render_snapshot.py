"""Renders one frame of a drumix job's snapshots with ParaView: the beads as spheres coloured by
species, the paddles and shaft (walls.xdmf) in grey and the drum's mantle and end plates as a faint
shell, looking along the drum's axis.

Run:  xvfb-run -a -s "-screen 0 1024x768x24" pvpython scripts/render_snapshot.py \\
          results/<study>/jobs/<id>/snapshots.xdmf picture.png [TIME]
(Debian's ParaView renders through X only; xvfb-run gives it a virtual display.) TIME [s of
rotation] picks the frame at or before it; the default is the last frame.
"""
import os
import sys

import paraview.simple as pvs

if len(sys.argv) < 2:
    sys.exit(__doc__)
# Absolute: ParaView's XDMF readers resolve the HDF5 file from the XDMF file's folder.
path = os.path.abspath(sys.argv[1])
png = sys.argv[2] if len(sys.argv) > 2 else "snapshot.png"
beads = pvs.XDMFReader(FileNames=[path])
times = beads.TimestepValues
times = list(times) if hasattr(times, "__len__") else [times]
time = times[-1]
if len(sys.argv) > 3:
    time = max([t for t in times if t <= float(sys.argv[3])] or [times[0]])

view = pvs.GetActiveViewOrCreate("RenderView")
view.ViewSize = [800, 600]
view.ViewTime = time

glyph = pvs.Glyph(Input=beads, GlyphType="Sphere")
glyph.OrientationArray = ["POINTS", "No orientation array"]
glyph.ScaleArray = ["POINTS", "radius"]
glyph.ScaleFactor = 2.0  # the sphere source has diameter 1
glyph.GlyphMode = "All Points"
display = pvs.Show(glyph, view)
pvs.ColorBy(display, ("POINTS", "species"))
display.LookupTable.RescaleTransferFunction(0.0, 1.0)  # the section pictures' colours

walls_path = os.path.join(os.path.dirname(path), "walls.xdmf")
if os.path.exists(walls_path):
    walls = pvs.XDMFReader(FileNames=[walls_path])
    # Cell array "wall": 0 is the drum (mantle and end plates), 1 and up its internals.
    internals = pvs.Threshold(Input=walls, Scalars=["CELLS", "wall"], LowerThreshold=0.5,
                              UpperThreshold=1e9)
    shown = pvs.Show(internals, view)
    shown.ColorArrayName = ["CELLS", ""]  # one colour, not the wall index
    shown.DiffuseColor = [0.55, 0.55, 0.55]
    drum = pvs.Threshold(Input=walls, Scalars=["CELLS", "wall"], LowerThreshold=-0.5,
                         UpperThreshold=0.5)
    shell = pvs.Show(drum, view)
    shell.ColorArrayName = ["CELLS", ""]
    shell.DiffuseColor = [0.3, 0.3, 0.3]
    shell.Opacity = 0.15

pvs.Render(view)  # the first render resets the camera: set ours after it
camera = view.GetActiveCamera()
camera.SetFocalPoint(0.0, 0.0, 0.0)
camera.SetPosition(0.0, -1.0, 0.0)  # looking along +y, the drum's axis
camera.SetViewUp(0.0, 0.0, 1.0)
view.ResetCamera(False)  # keeps the direction, fits the data
pvs.Render(view)
pvs.SaveScreenshot(png, view, ImageResolution=[800, 600])
print(f"wrote {png} (t = {time} s)")
