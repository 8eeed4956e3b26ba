#!/usr/bin/python3
"""tools/plot_fit.py, headless: it draws a PNG of the size it asks for from a fit_curve.csv, and
ends with status 3 when python3 cannot import matplotlib (here made so by a matplotlib package
on PYTHONPATH that refuses to import).

    plot_fit_test.py TOOLS/plot_fit.py
"""
import os
import struct
import subprocess
import sys
import tempfile
from pathlib import Path


def main():
    script = sys.argv[1]
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        curve = folder / "fit_curve.csv"
        rows = ["line,displacement,measured_force,fitted_force,residual"]
        for i in range(20):
            x = 1e-4 * i
            rows.append(f"{i + 2},{x},{1e3 * x * x},{1e3 * x * x + 1e-3},1e-3")
        curve.write_text("\n".join(rows) + "\n")
        figure = folder / "fit_curve.png"
        environment = dict(os.environ, MPLBACKEND="Agg")
        done = subprocess.run([sys.executable, script, str(curve), str(figure)], env=environment)
        assert done.returncode == 0, done.returncode
        data = figure.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
        width, height = struct.unpack(">II", data[16:24])
        # figsize 6 x 4 inches at 120 dpi
        assert (width, height) == (720, 480), (width, height)

        broken = folder / "broken" / "matplotlib"
        broken.mkdir(parents=True)
        (broken / "__init__.py").write_text("raise ImportError('no matplotlib here')\n")
        environment["PYTHONPATH"] = str(broken.parent)
        missing = subprocess.run(
            [sys.executable, script, str(curve), str(folder / "none.png")], env=environment
        )
        assert missing.returncode == 3, missing.returncode
        assert not (folder / "none.png").exists()
    print("plot_fit.py: a 720 x 480 PNG; status 3 without matplotlib")


if __name__ == "__main__":
    main()
