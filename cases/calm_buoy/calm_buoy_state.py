# ParaView Python state for cases/calm_buoy (File > Load State..., choose this .py, or: pvbatch calm_buoy_state.py RUN_DIR).
# The water around the buoy as the wave passes: the fluid particles (kind 0) of RUN_DIR/sph/particles.xdmf,
# coloured by speed, as points; a slab 3 m either side of the buoy's axis plane y = 18 m cut out so that the
# water over the deck shows in side view; the buoy's nodes and the lines from RUN_DIR/fe (when the FE wrote
# its fields there). Under pvbatch it also writes RUN_DIR/paraview/frame_NNNN.png for every time step.
# Not run on the project's machine (no ParaView installed there): the PNGs of the note come from
# scripts/calm_buoy_frames.py (matplotlib).
import glob
import os
import sys

from paraview.simple import *  # noqa: F401,F403

run = sys.argv[1] if len(sys.argv) > 1 else os.environ.get("CALM_BUOY_RUN", "out/calm_buoy")
particles = XDMFReader(registrationName="particles", FileNames=[os.path.join(run, "sph", "particles.xdmf")])
fluid = Threshold(registrationName="fluid", Input=particles)
fluid.Scalars = ["POINTS", "kind"]
fluid.LowerThreshold = -0.5
fluid.UpperThreshold = 0.5
speed = Calculator(registrationName="speed", Input=fluid)
speed.ResultArrayName = "speed"
speed.Function = "mag(velocity)"
slab = Clip(registrationName="slab", Input=speed)
slab.ClipType = "Box"
slab.ClipType.Position = [150.0, 15.0, -1.0]
slab.ClipType.Length = [100.0, 6.0, 40.0]
slab.Invert = 1

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [1400, 600]
disp = Show(slab, view)
disp.SetRepresentationType("Points")
disp.PointSize = 3
ColorBy(disp, ("POINTS", "speed"))
lut = GetColorTransferFunction("speed")
lut.RescaleTransferFunction(0.0, 8.0)
disp.SetScalarBarVisibility(view, True)
for fe_fields in sorted(glob.glob(os.path.join(run, "fe", "*.xdmf"))):
    fe = XDMFReader(registrationName=os.path.basename(fe_fields), FileNames=[fe_fields])
    fd = Show(fe, view)
    fd.SetRepresentationType("Surface With Edges")
    fd.AmbientColor = fd.DiffuseColor = [0.8, 0.1, 0.1]
view.CameraPosition = [199.5, -160.0, 20.0]
view.CameraFocalPoint = [199.5, 18.0, 20.0]
view.CameraViewUp = [0.0, 0.0, 1.0]
view.CameraParallelProjection = 1
view.CameraParallelScale = 30.0
Render(view)

if len(sys.argv) > 1:  # pvbatch calm_buoy_state.py RUN_DIR: the screenshots too
    out = os.path.join(run, "paraview")
    os.makedirs(out, exist_ok=True)
    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    for k, t in enumerate(particles.TimestepValues):
        scene.AnimationTime = t
        SaveScreenshot(os.path.join(out, f"frame_{k:04d}.png"), view, ImageResolution=[1400, 600])
