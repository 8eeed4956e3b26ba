#!/usr/bin/python3
"""`mcdem fit` on a curve mcdem made itself at a known γ (docs/validation.md, "Fitting γ"): runs
the scene once as it is (γ = 1.125), writes the plate's curve (its displacement down from where
it starts, and wall.top.fz), once as it is and once with normal noise of a fraction of the peak
force added, and fits each from --start.

    cases/hydrogel-compression/fit_gamma.py [--scene FILE] [--out DIR] [--start G] [--noise F]
        [--seed N] [--branch B] [--threads N] [--mcdem PATH]

Writes into DIR (default out/hydrogel-fit): truth/ (the run), curve.csv, curve_noisy.csv, and
fit/, fit_noisy/ (each fit's folder), and prints a row per fit: the true and the fitted γ, the
standard error, the misfit, the runs and their time. The default scene is the first loading of
multicontact.toml (multicontact-first-loading.toml).
"""
import argparse
import csv
import os
import random
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def plate_curve(probes):
    with open(probes) as f:
        rows = list(csv.DictReader(f))
    z0 = float(rows[0]["wall.top.z"])
    return [(z0 - float(r["wall.top.z"]), float(r["wall.top.fz"])) for r in rows]


def write_curve(path, curve):
    with open(path, "w") as f:
        f.write("displacement,force\n")
        for d, force in curve:
            f.write(f"{d!r},{force!r}\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scene", default=os.path.join(HERE, "multicontact-first-loading.toml"))
    parser.add_argument("--out", default=os.path.join(ROOT, "out", "hydrogel-fit"))
    parser.add_argument("--start", type=float, default=0.8)
    parser.add_argument("--noise", type=float, default=0.02,
                        help="standard deviation of the noise over the peak force")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--branch", default="all")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--mcdem", default=os.path.join(ROOT, "build", "mcdem"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    with open(args.scene) as f:
        truth = float(re.search(r"^geometric_factor = ([0-9.]+)", f.read(), re.M).group(1))

    truth_folder = os.path.join(args.out, "truth")
    if not os.path.exists(os.path.join(truth_folder, "probes.csv")):
        subprocess.run([args.mcdem, "run", args.scene, "--out", truth_folder, "--threads",
                        str(args.threads)], check=True, stdout=subprocess.DEVNULL)
    curve = plate_curve(os.path.join(truth_folder, "probes.csv"))
    peak = max(force for _, force in curve)
    rng = random.Random(args.seed)
    noisy = [(d, force + rng.gauss(0.0, args.noise * peak)) for d, force in curve]
    write_curve(os.path.join(args.out, "curve.csv"), curve)
    write_curve(os.path.join(args.out, "curve_noisy.csv"), noisy)

    print("| curve | true γ | fitted γ | standard error | misfit [N²] | rms residual [N] | runs "
          "| time [s] |")
    print("|---|---|---|---|---|---|---|---|")
    for name, label in (("curve", "as made"), ("curve_noisy", f"{100 * args.noise:g} % noise")):
        folder = os.path.join(args.out, "fit" + name[len("curve"):])
        started = time.monotonic()
        done = subprocess.run(
            [args.mcdem, "fit", args.scene, "--curve", os.path.join(args.out, name + ".csv"),
             "--start", str(args.start), "--branch", args.branch, "--out", folder, "--threads",
             str(args.threads)], capture_output=True, text=True)
        sys.stderr.write(done.stdout + done.stderr)
        if done.returncode != 0:
            return done.returncode
        seconds = time.monotonic() - started
        with open(os.path.join(folder, "fit_result.toml")) as f:
            result = f.read()

        def number(key):
            return float(re.search(rf"^{key} = ([^ \n]+)", result, re.M).group(1))

        print(f"| {label} | {truth} | {number('value'):.6f} | {number('sigma'):.2g} | "
              f"{number('misfit'):.3g} | {number('rms_residual'):.3g} | {number('runs'):.0f} | "
              f"{seconds:.0f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
