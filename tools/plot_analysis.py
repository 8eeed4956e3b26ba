#!/usr/bin/env python3
"""Draws the figures of `mcdem analyze` from the tables it wrote into FOLDER:

  analysis-forces.png       P(f/<f>) of the most loaded frame (largest <f>), log scale, with the
                            fitted exponential tail
  analysis-frames.png       per frame: the coordination with and without rattlers, the fabric
                            anisotropy and the contact exponents (effective and geometric)
  analysis-compression.png  the plate force against its advance since first contact (log-log,
                            the first loading marked and the fit F = A Delta^beta drawn), and the
                            mean contact overlaps against that advance

It reads analysis.csv, analysis-forces.csv, analysis.toml and, when there, analysis-plate.csv;
`mcdem analyze` runs it with MPLBACKEND=Agg, so no display is needed.
"""
import csv
import math
import os
import sys
import tomllib

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402


def read_rows(path):
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def finite(values):
    return all(math.isfinite(v) for v in values)


def plot_forces(frames, bins, path):
    loaded = [r for r in frames if math.isfinite(r["mean_force"]) and r["contacts"] > 0]
    fig, ax = plt.subplots(figsize=(5.5, 4))
    if loaded:
        chosen = max(loaded, key=lambda r: r["mean_force"])
        mine = [b for b in bins if b["frame"] == chosen["frame"] and b["count"] > 0]
        x = [(b["bin_low"] + b["bin_high"]) / 2 for b in mine]
        ax.semilogy(x, [b["density"] for b in mine], "o", ms=4, label="histogram")
        beta_f = chosen["tail_exponent"]
        if math.isfinite(beta_f):
            tail = [(xi, b["density"], b["count"]) for xi, b in zip(x, mine) if b["bin_low"] >= 1 - 1e-12]
            weight = sum(c for _, _, c in tail)
            # The fitted line through the count-weighted centre of the tail points.
            x0 = sum(xi * c for xi, _, c in tail) / weight
            y0 = sum(math.log(p) * c for _, p, c in tail) / weight
            xs = [min(xi for xi, _, _ in tail), max(xi for xi, _, _ in tail)]
            ax.semilogy(xs, [math.exp(y0 - beta_f * (xi - x0)) for xi in xs], "-",
                        label=f"tail fit, exp(-{beta_f:.3g} f/<f>)")
        ax.set_title(f"frame {int(chosen['frame'])}, t = {chosen['time']:.4g} s, "
                     f"{int(chosen['contacts'])} contacts", fontsize=9)
    ax.set_xlabel("f / <f>")
    ax.set_ylabel("P(f / <f>)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_frames(frames, path):
    t = [r["time"] for r in frames]
    fig, axes = plt.subplots(3, 1, figsize=(5.5, 7), sharex=True)
    axes[0].plot(t, [r["coordination"] for r in frames], "o-", ms=3, label="Z")
    axes[0].plot(t, [r["rattler_free_coordination"] for r in frames], "s-", ms=3,
                 label="Z without rattlers")
    axes[0].set_ylabel("coordination")
    axes[0].legend(fontsize=8)
    axes[1].plot(t, [r["fabric_anisotropy"] for r in frames], "o-", ms=3)
    axes[1].set_ylabel("fabric anisotropy")
    axes[2].plot(t, [r["contact_exponent"] for r in frames], "o-", ms=3, label="effective")
    axes[2].plot(t, [r["contact_exponent_geometric"] for r in frames], "s-", ms=3,
                 label="geometric")
    axes[2].axhline(1.5, color="grey", lw=0.8, ls="--")
    axes[2].set_ylabel("contact exponent")
    axes[2].set_xlabel("time [s]")
    axes[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_compression(plate, frames, summary, path):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    loading = [p for p in plate if p["first_loading"] == 1 and p["plate_advance"] > 0
               and p["plate_force"] > 0]
    axes[0].loglog([p["plate_advance"] for p in loading], [p["plate_force"] for p in loading],
                   "o", ms=3, label="first loading")
    fit = summary.get("compression", {})
    if loading and finite([fit.get("beta", math.nan), fit.get("prefactor", math.nan)]):
        xs = [min(p["plate_advance"] for p in loading), max(p["plate_advance"] for p in loading)]
        axes[0].loglog(xs, [fit["prefactor"] * x ** fit["beta"] for x in xs], "-",
                       label=f"F ~ Delta^{fit['beta']:.3g}")
    axes[0].set_xlabel("plate advance since first contact Delta [m]")
    axes[0].set_ylabel("plate force F [N]")
    axes[0].legend(fontsize=8)
    shown = [r for r in frames if r["plate_advance"] > 0 and r["mean_overlap"] > 0]
    axes[1].loglog([r["plate_advance"] for r in shown], [r["mean_overlap"] for r in shown], "o",
                   ms=3, label="<delta_L>")
    axes[1].loglog([r["plate_advance"] for r in shown], [r["mean_law_overlap"] for r in shown],
                   "s", ms=3, mfc="none", label="<delta> the law saw")
    axes[1].set_xlabel("plate advance since first contact Delta [m]")
    axes[1].set_ylabel("mean contact overlap [m]")
    axes[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit(f"usage: {sys.argv[0]} FOLDER (where mcdem analyze wrote its tables)")
    folder = sys.argv[1]
    frames = read_rows(os.path.join(folder, "analysis.csv"))
    bins = read_rows(os.path.join(folder, "analysis-forces.csv"))
    with open(os.path.join(folder, "analysis.toml"), "rb") as f:
        summary = tomllib.load(f)
    plot_forces(frames, bins, os.path.join(folder, "analysis-forces.png"))
    plot_frames(frames, os.path.join(folder, "analysis-frames.png"))
    plate_file = os.path.join(folder, "analysis-plate.csv")
    if os.path.exists(plate_file):
        plot_compression(read_rows(plate_file), frames, summary,
                         os.path.join(folder, "analysis-compression.png"))


if __name__ == "__main__":
    main()
