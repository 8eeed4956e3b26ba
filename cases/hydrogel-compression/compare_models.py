#!/usr/bin/python3
"""Runs the hydrogel compression (docs/model.md §5) with the classical and the multiple-contact
model and compares them: plate force against plate displacement, peak forces and their ratio, the
hysteresis of each cycle, wall times; optionally the sensitivity to γ and to the coupling mode,
and the contact forces at the largest compression.

    cases/hydrogel-compression/compare_models.py [--out DIR] [--threads N] [--sensitivity]
        [--contacts] [--analyze]

Writes into DIR (default out/hydrogel-compression): one folder per run with its probes.csv,
curves.csv, force_displacement.png, summary.md, and with --contacts contacts_CASE.csv and
force_distribution.png; with --analyze, frames every 10 ms and `mcdem analyze` of both models
(each folder's analysis.* files, and β, the overlap link and the contact exponents in
summary.md). Needs the mcdem executable (build/mcdem) and Debian's python3-matplotlib
(and python3-h5py for --contacts).
"""
import argparse
import csv
import os
import re
import subprocess
import sys
import time
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TOP_START = 0.1676430125  # [m], docs/model.md §5
# The plate program: down, up, down, up, 0.3 s each (classical.toml).
BRANCHES = [(0.0, 0.3, 1, "loading"), (0.3, 0.6, 1, "unloading"), (0.6, 0.9, 2, "loading"),
            (0.9, 1.2, 2, "unloading")]


def scene_variant(base, out_dir, name, replacements):
    """A copy of a case scene with some keys changed, its data path made absolute."""
    text = open(os.path.join(HERE, base)).read()
    text = text.replace('file = "data/', 'file = "' + os.path.join(HERE, "data") + "/")
    for pattern, value in replacements:
        text, count = re.subn(pattern, value, text, flags=re.M)
        if count != 1:
            sys.exit(f"compare_models: cannot set {pattern!r} in {base}")
    path = os.path.join(out_dir, name + ".toml")
    with open(path, "w") as f:
        f.write(text)
    return path


def contacts_at(frames_file, time_s):
    """Grain pairs carrying force in the frame at time_s: tags, point, unit normal, |F_n|, δ_L,
    δ_eff (δ_L again for the classical model)."""
    import h5py
    import numpy as np
    with h5py.File(frames_file, "r") as f:
        frame = int(np.argmin(np.abs(f["time"][: len(f["step"])] - time_s)))
        start = int(f["contacts/frame_start"][frame])
        end = start + int(f["contacts/frame_count"][frame])
        c = f["contacts"]
        force = c["normal_force"][start:end]
        magnitude = np.linalg.norm(force, axis=1)
        overlap = c["overlap"][start:end]
        effective = c["effective_overlap"][start:end] if "effective_overlap" in c else overlap
        keep = magnitude > 0
        return {"pair": c["pair"][start:end][keep], "point": c["point"][start:end][keep],
                "normal": force[keep] / magnitude[keep, None], "force": magnitude[keep],
                "overlap": overlap[keep], "effective_overlap": effective[keep],
                "time": float(f["time"][frame])}


def write_contacts(contacts, path):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["tag_a", "tag_b", "x", "y", "z", "nx", "ny", "nz", "normal_force_N",
                    "overlap_m", "effective_overlap_m"])
        for k in range(len(contacts["force"])):
            w.writerow([*contacts["pair"][k], *(f"{v:.9g}" for v in contacts["point"][k]),
                        *(f"{v:.9g}" for v in contacts["normal"][k]),
                        f"{contacts['force'][k]:.9g}", f"{contacts['overlap'][k]:.9g}",
                        f"{contacts['effective_overlap'][k]:.9g}"])


def plot_force_distribution(by_model, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    fig, ax = plt.subplots(figsize=(6, 4.5))
    bins = np.linspace(0, 5, 26)
    for name, contacts in by_model.items():
        f = contacts["force"] / contacts["force"].mean()
        density, edges = np.histogram(f, bins=bins, density=True)
        centres = 0.5 * (edges[1:] + edges[:-1])
        ax.semilogy(centres[density > 0], density[density > 0], "o-",
                    label=f"{name} ({len(f)} contacts)")
    ax.set_xlabel("f / <f>")
    ax.set_ylabel("P(f / <f>)")
    ax.set_title("grain contact forces at the largest compression (t = 0.3 s)")
    ax.legend()
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def run(mcdem, scene, out_dir, threads):
    start = time.monotonic()
    subprocess.run([mcdem, "run", scene, "--out", out_dir, "--threads", str(threads),
                    "--overwrite"], check=True,
                   stdout=subprocess.DEVNULL)
    return time.monotonic() - start


def analysis_of(mcdem, folder, name):
    """`mcdem analyze` of a run's folder, and what it found, as a line of summary.md."""
    subprocess.run([mcdem, "analyze", folder, "--overwrite"], check=True,
                   stdout=subprocess.DEVNULL)
    with open(os.path.join(folder, "analysis.toml"), "rb") as f:
        summary = tomllib.load(f)
    with open(os.path.join(folder, "analysis.csv"), newline="") as f:
        deepest = [r for r in csv.DictReader(f) if abs(float(r["time"]) - 0.3) < 1e-9][0]
    c, link = summary["compression"], summary["overlap_link"]
    return (f"{name} analysis: F ~ Delta^{c['beta']:.4g} over {c['rows']} probe rows of the first "
            f"loading (Delta up to {1e3 * c['largest_advance']:.3g} mm); <delta_L> ~ "
            f"Delta^{link['exponent']:.4g}, <delta> of the law ~ Delta^{link['exponent_law']:.4g} "
            f"over {link['frames']} frames; at t = 0.3 s contact exponent "
            f"{float(deepest['contact_exponent']):.4g} (geometric "
            f"{float(deepest['contact_exponent_geometric']):.4g}), tail exponent "
            f"{float(deepest['tail_exponent']):.4g}, Z = {float(deepest['coordination']):.4g} "
            f"({float(deepest['rattler_free_coordination']):.4g} without rattlers), fabric "
            f"anisotropy {float(deepest['fabric_anisotropy']):.4g}")


def read_probes(path):
    rows = list(csv.DictReader(open(path)))
    return [(float(r["time"]), 1e3 * (TOP_START - float(r["wall.top.z"])), float(r["wall.top.fz"]))
            for r in rows]


def branch_of(t):
    for start, end, cycle, branch in BRANCHES:
        if start <= t <= end + 1e-12:
            return cycle, branch
    return None


def hysteresis(samples, cycle):
    """∮ F dz of the plate over one cycle, in J: the energy the packing dissipated."""
    start, end = BRANCHES[2 * cycle - 2][0], BRANCHES[2 * cycle - 1][1]
    points = [(d, f) for t, d, f in samples if start <= t <= end + 1e-12]
    return sum(0.5 * (f0 + f1) * (d1 - d0) * 1e-3
               for (d0, f0), (d1, f1) in zip(points, points[1:]))


def plot_curves(curves, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 5))
    styles = {"classical": "tab:blue", "multicontact": "tab:red"}
    for name, samples in curves.items():
        for start, end, cycle, branch in BRANCHES:
            part = [(d, f) for t, d, f in samples if start <= t <= end + 1e-12]
            ax.plot([d for d, _ in part], [f for _, f in part], color=styles.get(name, "k"),
                    linestyle="-" if branch == "loading" else "--",
                    alpha=1.0 if cycle == 1 else 0.55,
                    label=f"{name}, cycle {cycle} {branch}")
    ax.set_xlabel("plate displacement [mm]")
    ax.set_ylabel("vertical force on the top plate [N]")
    ax.set_title("514 hydrogel grains, uniaxial compression (docs/model.md §5)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default=os.path.join(ROOT, "out", "hydrogel-compression"))
    parser.add_argument("--mcdem", default=os.path.join(ROOT, "build", "mcdem"))
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--sensitivity", action="store_true",
                        help="also run γ in {0.8, 1.0, 1.125, 1.2, 1.4} and the iterated mode")
    parser.add_argument("--contacts", action="store_true",
                        help="write the contacts at the largest compression and P(f/<f>)")
    parser.add_argument("--analyze", action="store_true",
                        help="frames every 10 ms and `mcdem analyze` of both models")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    runs = {"classical": ("classical.toml", []), "multicontact": ("multicontact.toml", [])}
    if args.sensitivity:
        for gamma in (0.8, 1.0, 1.2, 1.4):
            runs[f"gamma_{gamma}"] = ("multicontact.toml",
                                      [(r"^geometric_factor = .*$", f"geometric_factor = {gamma}")])
        runs["iterated"] = ("multicontact.toml",
                            [(r"^coupling = .*$", 'coupling = "iterated"\ntolerance = 1e-6')])
    curves, wall_times = {}, {}
    # Frames at every quarter of the program, so the largest compressions (0.3 s, 0.9 s) are in;
    # every 10 ms for the analysis.
    frames_every = 1000 if args.analyze else 30000
    frames = [(r"^(every = 200)$", f'\\1\n\n[output.frames]\nevery = {frames_every}\n'
                                 'fields = ["contacts", "walls"]')
              ] if args.contacts or args.analyze else []
    for name, (base, replacements) in runs.items():
        folder = os.path.join(args.out, name)
        scene = scene_variant(base, args.out, name,
                              replacements + [(r"^every = .*$", "every = 200")] + frames)
        wall_times[name] = run(args.mcdem, scene, folder, args.threads)
        curves[name] = read_probes(os.path.join(folder, "probes.csv"))
        print(f"{name}: {wall_times[name]:.1f} s", file=sys.stderr)

    with open(os.path.join(args.out, "curves.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["model", "cycle", "branch", "time_s", "plate_displacement_mm",
                    "plate_force_N"])
        for name in ("classical", "multicontact"):
            for t, d, force in curves[name]:
                cycle, branch = branch_of(t)
                w.writerow([name, cycle, branch, f"{t:.6g}", f"{d:.6g}", f"{force:.6g}"])
    plot_curves({k: curves[k] for k in ("classical", "multicontact")},
                os.path.join(args.out, "force_displacement.png"))

    peak = {name: max(f for _, _, f in samples) for name, samples in curves.items()}
    at_largest = {name: [f for t, _, f in samples if abs(t - 0.3) < 1e-9 or abs(t - 0.9) < 1e-9]
                  for name, samples in curves.items()}
    lines = ["| model | peak plate force [N] | ratio to classical | force at largest compression, "
             "cycles 1 and 2 [N] | hysteresis cycle 1, 2 [mJ] | wall time [s] |",
             "|---|---|---|---|---|---|"]
    for name in curves:
        lines.append(f"| {name} | {peak[name]:.3f} | {peak[name] / peak['classical']:.2f} | "
                     + ", ".join(f"{f:.3f}" for f in at_largest[name]) + " | "
                     + ", ".join(f"{1e3 * hysteresis(curves[name], c):.2f}" for c in (1, 2))
                     + f" | {wall_times[name]:.1f} |")
    if args.contacts:
        by_model = {}
        for name in ("classical", "multicontact"):
            by_model[name] = contacts_at(os.path.join(args.out, name, "frames.h5"), 0.3)
            write_contacts(by_model[name], os.path.join(args.out, f"contacts_{name}.csv"))
        plot_force_distribution(by_model, os.path.join(args.out, "force_distribution.png"))
        for name, c in by_model.items():
            lines.append(f"\n{name} at t = {c['time']:.3g} s: {len(c['force'])} grain contacts, "
                         f"<f> = {c['force'].mean():.4g} N, max f/<f> = "
                         f"{c['force'].max() / c['force'].mean():.2f}")
    if args.analyze:
        for name in ("classical", "multicontact"):
            lines.append("\n" + analysis_of(args.mcdem, os.path.join(args.out, name), name))
    summary = "\n".join(lines) + f"\n\n{args.threads} thread(s); `{' '.join(sys.argv)}`\n"
    open(os.path.join(args.out, "summary.md"), "w").write(summary)
    print(summary)


if __name__ == "__main__":
    main()
