#!/usr/bin/python3
"""The hydrogel case run by `mcdem run` and by lmp_mcdem at 1, 2 and 4 ranks: the grains'
positions and the plate's force agree to 1e-9 relative over the first 200 steps. MODEL is
classical (cases/hydrogel-compression/classical.toml against examples/in.hydrogel-classical) or
the multiple-contact model, lagged or iterated (multicontact.toml with that coupling and the gap
fixed at GAP on both sides, against examples/in.hydrogel-multicontact).

What limits the agreement is the order of the sums: mcdem adds a grain's contacts in its own row
order, LAMMPS in its neighbour list's, and each pair is evaluated with the other grain first in
one of them, so each force differs from step 0 on by rounding (~1e-16), which a packing amplifies
like any perturbation. To show that it grows only as that chaos does, the same case is also run
by mcdem with every grain moved by 1e-15 of its position: the difference of the two mcdem runs is
the chaos of the case alone, and LAMMPS' difference must stay within a factor of it.
Usage: hydrogel_agreement.py MCDEM LMP_MCDEM WORK_FOLDER MODEL [RANKS ...]
       [--steps N --frames M --report]
With --report it prints the differences over N steps, a frame every M, and checks nothing: how
the difference grows beyond the 200 steps, against the perturbed mcdem run's (docs/lammps.md).
"""
import csv
import math
import os
import re
import subprocess
import sys

import h5py

sys.path.insert(0, os.path.dirname(__file__))
from lammps_runs import read_dump, run_lammps  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CASE = os.path.join(ROOT, "cases", "hydrogel-compression")
DECKS = {"classical": os.path.join(ROOT, "lammps", "examples", "in.hydrogel-classical"),
         "lagged": os.path.join(ROOT, "lammps", "examples", "in.hydrogel-multicontact"),
         "iterated": os.path.join(ROOT, "lammps", "examples", "in.hydrogel-multicontact")}
SCENES = {"classical": "classical.toml", "lagged": "multicontact.toml",
          "iterated": "multicontact.toml"}
GAP = 5e-4  # [m] the multiple-contact gap, fixed on both sides (the deck's default)
STEPS, FRAMES = 200, 50
# 1e-9 is the agreement asked for; the runs reach ~1e-13 (rounding grown over 200 steps).
TOLERANCE = 1e-9
# The rounding of LAMMPS' sums against mcdem's is a perturbation of ~1e-16 at every step, the
# moved grains one of 1e-15 once: the first may grow up to some hundred times the second's
# difference and still be the same chaos; a wrong force (a law or a wall that differs) would
# give a difference orders of magnitude larger, not bounded by it.
CHAOS_FACTOR = 1000.0


def mcdem_scene(folder, data, model):
    text = open(os.path.join(CASE, SCENES[model])).read()
    if model != "classical":
        text = re.sub(r'(?m)^coupling = .*$', f'coupling = "{model}"\ngap = {GAP!r}', text)
    text = text.replace('file = "data/hydrogel-514.data"', f'file = "{data}"')
    text = re.sub(r"(?m)^duration = .*$", f"duration = {STEPS * 1e-5!r}", text)
    text = re.sub(r"(?m)^every = .*$", "every = 1\n\n[output.frames]\nevery = "
                  f'{FRAMES}\nfields = ["position"]', text)
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "scene.toml")
    with open(path, "w") as f:
        f.write(text)
    return path


def moved_data(folder):
    """The case's data file with every grain's x moved by ±1e-15 of itself, by turns."""
    lines = open(os.path.join(CASE, "data", "hydrogel-514.data")).read().split("\n")
    first = lines.index("Atoms") + 2
    k = first
    while lines[k].strip():
        fields = lines[k].split()
        fields[4] = repr(float(fields[4]) * (1.0 + (1e-15 if (k - first) % 2 else -1e-15)))
        lines[k] = " ".join(fields)
        k += 1
    path = os.path.join(folder, "moved.data")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path


def run_mcdem(mcdem, folder, data, model):
    scene = mcdem_scene(folder, data, model)
    subprocess.run([mcdem, "run", scene, "--out", os.path.join(folder, "out"), "--threads", "1",
                    "--overwrite"], check=True, capture_output=True)
    with h5py.File(os.path.join(folder, "out", "frames.h5")) as f:
        positions = {int(s): f["/particles/position"][k].tolist() for k, s in enumerate(f["/step"])}
    with open(os.path.join(folder, "out", "probes.csv")) as f:
        force = {int(r["step"]): float(r["wall.top.fz"]) for r in csv.DictReader(f)}
    return positions, force


def run_launcher(launcher, folder, ranks, model):
    variables = {"data": os.path.join(CASE, "data", "hydrogel-514.data"), "steps": STEPS,
                 "every": 1, "frames": FRAMES}
    if model != "classical":
        variables.update({"coupling": model, "gap": GAP})
    run_lammps(launcher, open(DECKS[model]).read(), folder, ranks, variables)
    frames = read_dump(os.path.join(folder, "grains.dump"))
    positions = {s: list(zip(c["x"], c["y"], c["z"])) for s, c in frames.items()}
    force = {}
    step = 0  # fix print writes the set-up step too
    for line in open(os.path.join(folder, "wall.txt")):
        if line.startswith("#"):
            continue
        force[step] = float(line.split()[1])
        step += 1
    return positions, force


def differences(a, b):
    """Per frame the largest |Δx|/|x| over the grains, and over the steps |Δf_z| / max |f_z|."""
    by_frame = {s: max(math.dist(p, q) / math.dist(q, (0, 0, 0)) for p, q in zip(a[0][s], b[0][s]))
                for s in sorted(set(a[0]) & set(b[0]))}
    steps = sorted(set(a[1]) & set(b[1]))
    scale = max(abs(b[1][s]) for s in steps)
    force = max(abs(a[1][s] - b[1][s]) for s in steps) / scale
    return by_frame, force, len(steps)


def main():
    global STEPS, FRAMES
    args = sys.argv[1:]
    report = "--report" in args
    if report:
        args.remove("--report")
    for flag in ("--steps", "--frames"):
        if flag in args:
            k = args.index(flag)
            value = int(args[k + 1])
            del args[k:k + 2]
            if flag == "--steps":
                STEPS = value
            else:
                FRAMES = value
    mcdem, launcher, work, model = args[0:4]
    ranks = [int(r) for r in args[4:]] or [1, 2, 4]
    os.makedirs(work, exist_ok=True)
    reference = run_mcdem(mcdem, os.path.join(work, "mcdem"),
                          os.path.join(CASE, "data", "hydrogel-514.data"), model)
    chaos_folder = os.path.join(work, "mcdem-moved")
    os.makedirs(chaos_folder, exist_ok=True)
    chaos = differences(run_mcdem(mcdem, chaos_folder, moved_data(chaos_folder), model),
                        reference)
    print("mcdem, the grains moved by 1e-15: positions " +
          " ".join(f"{s}:{d:.1e}" for s, d in chaos[0].items()) + f"; plate force {chaos[1]:.1e}")
    failures = []
    for n in ranks:
        frames, force, steps = differences(
            run_launcher(launcher, os.path.join(work, f"lammps-{n}"), n, model), reference)
        print(f"lmp_mcdem at {n} rank(s): positions " +
              " ".join(f"{s}:{d:.1e}" for s, d in frames.items()) +
              f"; plate force over {steps} steps {force:.1e}")
        if steps != STEPS + 1:
            failures.append(f"{n} ranks: {steps} steps of plate force, not {STEPS + 1}")
        if sorted(frames) != list(range(0, STEPS + 1, FRAMES)):
            failures.append(f"{n} ranks: frames at {sorted(frames)}")
        worst = max(max(frames.values()), force)
        if not worst <= TOLERANCE:
            failures.append(f"{n} ranks: difference {worst:.2e} > {TOLERANCE}")
        bound = CHAOS_FACTOR * max(max(chaos[0].values()), chaos[1])
        if not worst <= bound:
            failures.append(f"{n} ranks: difference {worst:.2e} beyond the case's chaos "
                            f"({CHAOS_FACTOR:g} × {bound / CHAOS_FACTOR:.2e})")
    assert report or not failures, "\n".join(failures)


if __name__ == "__main__":
    main()
