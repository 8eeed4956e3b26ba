#!/usr/bin/python3
"""Draws the measured and the fitted force curve of `mcdem fit` from its fit_curve.csv.

    tools/plot_fit.py DIR/fit_curve.csv DIR/fit_curve.png

`mcdem fit` runs it when python3 is there; without matplotlib it ends with status 3, which the
command reports as a skipped figure. The figure needs no display (the Agg backend).
"""
import csv
import sys

MISSING_MATPLOTLIB = 3


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    source, figure = sys.argv[1], sys.argv[2]
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return MISSING_MATPLOTLIB
    with open(source, newline="") as f:
        reader = csv.DictReader(f)
        abscissa = reader.fieldnames[1]
        rows = list(reader)
    x = [float(r[abscissa]) for r in rows]
    measured = [float(r["measured_force"]) for r in rows]
    fitted = [float(r["fitted_force"]) for r in rows]
    scale, unit = (1e3, "mm") if abscissa == "displacement" else (1.0, "s")
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot([v * scale for v in x], measured, "o", ms=3, color="0.4", label="measured")
    ax.plot([v * scale for v in x], fitted, "-", color="C0", label="fitted")
    ax.set_xlabel(f"wall {abscissa} [{unit}]")
    ax.set_ylabel("wall force [N]")
    ax.legend()
    fig.tight_layout()
    fig.savefig(figure, dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
