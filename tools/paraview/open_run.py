"""Opens a usph run in ParaView: the particles of every set that is not a boundary, drawn as point sprites of the
run's particle radius and coloured by speed (velocity magnitude), the boundary hidden.

  In ParaView:  paraview --script=tools/paraview/open_run.py      (asks nothing: set USPH_RUN=RUN_DIR first)
  Headless:     pvpython --force-offscreen-rendering tools/paraview/open_run.py RUN_DIR \\
                    [--screenshot FILE.png] [--frame N] [--size WxH]

RUN_DIR is the output folder of `usph run` (particles.pvd, run.yaml). With --screenshot the script saves frame N
(default: the last) and exits; the numbers it prints (points shown, time) let a test check what it drew.
"""
import os
import re
import sys

try:
    from paraview import simple as pv
except ImportError:
    sys.exit("open_run.py needs ParaView's Python: run it with pvpython or paraview --script (Debian packages "
             "paraview and python3-paraview; scripts/install-deps --viewers installs them)")


def read_run(run_dir):
    """dimensions, particle spacing and the boundary flags by set index, from run.yaml (no yaml module needed)."""
    path = os.path.join(run_dir, "run.yaml")
    if not os.path.exists(path):
        sys.exit("open_run.py: %s not found: is %s the output folder of `usph run`?" % (path, run_dir))
    text = open(path).read()
    dims = int(re.search(r"^dimensions: (\d)", text, re.M).group(1))
    spacing = float(re.search(r"^particle_spacing: ([0-9.eE+-]+)", text, re.M).group(1))
    boundary = [b == "true" for b in re.findall(r"\{name: [^,]+, boundary: (true|false)\}", text)]
    return dims, spacing, boundary


def parse_args(argv):
    args = {"run": os.environ.get("USPH_RUN", ""), "screenshot": None, "frame": None, "size": (960, 540)}
    rest = list(argv)
    while rest:
        a = rest.pop(0)
        if a == "--screenshot":
            args["screenshot"] = rest.pop(0)
        elif a == "--frame":
            args["frame"] = int(rest.pop(0))
        elif a == "--size":
            w, h = rest.pop(0).split("x")
            args["size"] = (int(w), int(h))
        else:
            args["run"] = a
    if not args["run"]:
        sys.exit("usage: pvpython tools/paraview/open_run.py RUN_DIR [--screenshot FILE.png] [--frame N] [--size WxH]")
    return args


def main(argv):
    args = parse_args(argv)
    run_dir = os.path.abspath(args["run"])
    dims, spacing, boundary = read_run(run_dir)
    series = pv.PVDReader(FileName=os.path.join(run_dir, "particles.pvd"))
    times = list(series.TimestepValues) if series.TimestepValues else [0.0]
    frame = len(times) - 1 if args["frame"] is None else args["frame"]
    view = pv.GetActiveViewOrCreate("RenderView")
    view.ViewSize = list(args["size"])
    view.ViewTime = times[frame]
    shown = 0
    # One threshold per set that is not a boundary: set_index is a point array on vertex cells.
    for index, is_boundary in enumerate(boundary):
        if is_boundary:
            continue
        part = pv.Threshold(Input=series, Scalars=["POINTS", "set_index"], LowerThreshold=index - 0.5,
                            UpperThreshold=index + 0.5)
        display = pv.Show(part, view)
        display.SetRepresentationType("Point Gaussian")
        display.GaussianRadius = 0.6 * spacing
        pv.ColorBy(display, ("POINTS", "velocity", "Magnitude"))
        display.RescaleTransferFunctionToDataRange(True, False)
        display.SetScalarBarVisibility(view, True)
        part.UpdatePipeline(times[frame])
        shown += part.GetDataInformation().GetNumberOfPoints()
    if dims == 2:
        view.InteractionMode = "2D"
        view.CameraPosition = [0, 0, 1]
        view.CameraFocalPoint = [0, 0, 0]
        view.CameraViewUp = [0, 1, 0]
    pv.ResetCamera(view)
    print("open_run.py: %d particles shown at t = %g s (frame %d of %d)" % (shown, times[frame], frame, len(times)))
    if args["screenshot"]:
        pv.SaveScreenshot(args["screenshot"], view, ImageResolution=list(args["size"]))
        print("open_run.py: saved", args["screenshot"])
    else:
        pv.Render(view)


if __name__ == "__main__":
    main(sys.argv[1:])
