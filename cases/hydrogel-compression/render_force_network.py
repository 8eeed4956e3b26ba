#!/usr/bin/env python3
"""Renders the force network of the hydrogel compression (multicontact.toml) at its deepest
compression, the top plate's lowest point at t = 0.3 s, into docs/force-network.png: the
contact network of frames.xdmf drawn by ParaView (pvbatch), each strut joining two grains'
centres, coloured and thickened by its normal force, over the grains drawn faintly.

usage: render_force_network.py [--mcdem build/mcdem] [--out docs/force-network.png]

Runs the first 30 000 steps of the case with a frame at the start and at the deepest point
(a minute or less), then renders the last frame under pvbatch (xvfb-run gives it a display).
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
DEEPEST_STEP = 30000  # t = 0.3 s at dt = 1e-5: the first turn of walls.motion's top plate


def scene():
    text = (HERE / "multicontact.toml").read_text()
    text = text.replace('file = "data/hydrogel-514.data"',
                        f'file = "{HERE / "data" / "hydrogel-514.data"}"')
    text = text.replace("duration = 1.2 # 120 000 steps", "steps = %d" % DEEPEST_STEP)
    assert f"steps = {DEEPEST_STEP}" in text, "multicontact.toml no longer sets duration = 1.2"
    return text + f"""
[output.frames]
every = {DEEPEST_STEP}
fields = ["position", "contacts", "walls"]
"""


def render(xdmf, png):
    from paraview import simple

    reader = simple.XDMFReader(FileNames=[str(xdmf)])
    time = reader.TimestepValues[-1]
    view = simple.CreateView("RenderView")
    view.ViewSize = [900, 750]
    view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    view.OrientationAxesVisibility = 0
    view.ViewTime = time
    blocks = {name: simple.ExtractBlock(Input=reader, Selectors=[f"/Root/{name}"])
              for name in ("grains", "contact_network")}

    grains = simple.Glyph(Input=simple.MergeBlocks(Input=blocks["grains"]), GlyphType="Sphere")
    grains.ScaleArray = ["POINTS", "radius"]
    grains.ScaleFactor = 2.0  # the sphere's unit size is a diameter
    grains.GlyphMode = "All Points"
    grains.GlyphType.ThetaResolution = 16
    grains.GlyphType.PhiResolution = 12
    shown = simple.Show(grains, view)
    simple.ColorBy(shown, None)
    shown.DiffuseColor = [0.75, 0.8, 0.85]
    shown.Opacity = 0.12

    magnitude = simple.Calculator(Input=blocks["contact_network"], AttributeType="Cell Data",
                                  ResultArrayName="normal force [N]",
                                  Function="mag(normal_force)")
    lines = simple.ExtractSurface(Input=simple.MergeBlocks(
        Input=simple.CellDatatoPointData(Input=magnitude)))  # the tube filter takes polylines
    tubes = simple.Tube(Input=lines)
    tubes.Scalars = ["POINTS", "normal force [N]"]
    tubes.VaryRadius = "By Scalar"
    tubes.Radius = 0.0003
    tubes.RadiusFactor = 8.0
    tubes.NumberofSides = 10
    struts = simple.Show(tubes, view)
    simple.ColorBy(struts, ("POINTS", "normal force [N]"))
    lut = simple.GetColorTransferFunction("normalforceN")
    lut.ApplyPreset("Inferno (matplotlib)", True)
    lut.InvertTransferFunction()
    struts.SetScalarBarVisibility(view, True)
    bar = simple.GetScalarBar(lut, view)
    bar.Title = "normal force [N]"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]

    view.CameraPosition = [0.45, -0.35, 0.30]
    view.CameraFocalPoint = [0.0826, 0.0829, 0.07]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    simple.ResetCamera(view)
    simple.SaveScreenshot(str(png), view, ImageResolution=[900, 750])


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mcdem", type=Path, default=ROOT / "build" / "mcdem")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "force-network.png")
    parser.add_argument("--render", type=Path, help=argparse.SUPPRESS)  # inside pvbatch
    args = parser.parse_args()
    if args.render:
        render(args.render, args.out.resolve())
        # pvbatch 5.11 under Xvfb ends with a GLXBadContext error, and exit status 1, while it
        # tears down the render view after the picture is written; it is left to the system.
        sys.stdout.flush()
        os._exit(0)
    with tempfile.TemporaryDirectory(prefix="mcdem_force_network_") as scratch:
        scratch = Path(scratch)
        (scratch / "scene.toml").write_text(scene())
        subprocess.run([str(args.mcdem.resolve()), "run", str(scratch / "scene.toml"), "--out",
                        str(scratch / "out")], check=True, stdout=subprocess.DEVNULL)
        display = ["xvfb-run", "-a"] if shutil.which("xvfb-run") else []
        subprocess.run(display + ["pvbatch", str(Path(__file__).resolve()), "--render",
                                  str(scratch / "out" / "frames.xdmf"), "--out",
                                  str(args.out.resolve())], check=True)
    try:
        from PIL import Image  # with matplotlib; a palette of 256 colours makes it a third
        Image.open(args.out).convert("RGB").quantize(256).save(args.out, optimize=True)
    except ImportError:
        pass
    print(f"render_force_network: wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
