#!/usr/bin/python3
"""A periodic packing of 10⁴ glass grains from `mcdem pack --periodic`, run by `mcdem run` (its
own scene) and by lmp_mcdem on examples/in.periodic-packing at 1, 2 and 4 ranks: positions
(relative to the cell's edge, nearest image) and the cell's pressure agree to 1e-9 over the
first 200 steps, with MODEL classical (Hertz, restitution damping, Mindlin), rolling (the same
with constant-torque rolling resistance, μ_r = 0.1), hooke (a linear spring, k = 1e4 N/m,
instead of Hertz), or the multiple-contact model lagged or iterated (γ = 1.125, the gap fixed at
GAP on both sides). The pressure on LAMMPS' side is its virial pressure plus Σ m v²/(3V), which is
the scene's cell.pressure (contacts and the grains' m v ⊗ v, docs/user-guide.md).
Usage: periodic_agreement.py MCDEM LMP_MCDEM WORK_FOLDER MODEL [RANKS ...]
"""
import csv
import os
import re
import subprocess
import sys

import h5py

sys.path.insert(0, os.path.dirname(__file__))
from lammps_runs import read_dump, run_lammps  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DECK = os.path.join(os.path.dirname(HERE), "examples", "in.periodic-packing")
STEPS, FRAMES, DT = 200, 50, 1.7e-7  # dt below the scene's automatic 1.714e-7
GAP = 5e-5  # [m] 0.05 of the mean radius
ROLLING = 0.1  # μ_r
STIFFNESS = 1e4  # [N/m] a spring period of 3e-5 s for the lightest grain, far above dt
# Asked for; both sides evaluate the same law on the same inputs, and what differs is the order
# of each grain's sum of contacts (~1e-16 a step), which 200 steps of a jammed packing do not
# raise anywhere near 1e-9.
TOLERANCE = 1e-9


def main():
    mcdem, launcher, work, model = sys.argv[1:5]
    ranks = [int(r) for r in sys.argv[5:]] or [1, 2, 4]
    os.makedirs(work, exist_ok=True)
    data = os.path.join(work, "periodic-10k.data")
    subprocess.run([mcdem, "pack", "--count", "10000", "--seed", "1", "--periodic", "--threads",
                    "1", "-o", data], check=True, capture_output=True)
    scene = open(data[:-len(".data")] + ".toml").read()
    scene = re.sub(r'(?m)^dt = .*$', f"dt = {DT!r}", scene)
    scene = re.sub(r"(?m)^steps = .*$", f"steps = {STEPS}", scene)
    if model == "rolling":
        scene = scene.replace("friction = true", "friction = true\nrolling = true", 1)
        scene = scene.replace("friction = 0.5", f"friction = 0.5\nrolling_friction = {ROLLING!r}", 1)
    elif model == "hooke":
        scene = scene.replace("friction = true", f'friction = true\nnormal = "hooke"\n'
                              f"stiffness = {STIFFNESS!r}", 1)
    elif model != "classical":
        scene = scene.replace("[[materials]]", "[model.multi_contact]\ngeometric_factor = 1.125\n"
                              f'coupling = "{model}"\ngap = {GAP!r}\n\n[[materials]]', 1)
    scene += f'\n[output]\nevery = 1\n\n[output.frames]\nevery = {FRAMES}\nfields = ["position"]\n'
    scene_path = os.path.join(work, "scene.toml")
    with open(scene_path, "w") as f:
        f.write(scene)
    out = os.path.join(work, "mcdem")
    subprocess.run([mcdem, "run", scene_path, "--out", out, "--threads", "1", "--overwrite"],
                   check=True, capture_output=True)
    with h5py.File(os.path.join(out, "frames.h5")) as f:
        reference = {int(s): f["/particles/position"][k].tolist() for k, s in enumerate(f["/step"])}
        edge = [float(v) for v in f["/cell/length"][0]]
    with open(os.path.join(out, "probes.csv")) as f:
        pressure = {int(r["step"]): float(r["cell.pressure"]) for r in csv.DictReader(f)}

    failures = []
    for n in ranks:
        folder = os.path.join(work, f"lammps-{n}")
        variables = {"data": data, "steps": STEPS, "every": 1, "frames": FRAMES, "dt": DT}
        if model == "rolling":
            variables.update({"rolling": "constant_torque", "rolling_friction": ROLLING})
        elif model == "hooke":
            variables.update({"normal": "hooke", "law_parameter": "stiffness",
                              "law_value": STIFFNESS})
        elif model != "classical":
            variables.update({"overlap": "induced", "coupling": model, "gap": GAP})
        run_lammps(launcher, open(DECK).read(), folder, n, variables)
        frames = read_dump(os.path.join(folder, "grains.dump"))
        position_differences = {}
        for step, columns in frames.items():
            worst = 0.0
            for k, q in enumerate(reference[step]):
                for axis, name in enumerate("xyz"):
                    d = columns[name][k] - q[axis]
                    d -= edge[axis] * round(d / edge[axis])
                    worst = max(worst, abs(d) / edge[axis])
            position_differences[step] = worst
        theirs = [float(line) for line in open(os.path.join(folder, "pressure.txt"))
                  if not line.startswith("#")]
        scale = max(abs(p) for p in pressure.values())
        pressure_difference = max(abs(theirs[s] - pressure[s]) for s in range(len(theirs))) / scale
        print(f"lmp_mcdem at {n} rank(s): positions " +
              " ".join(f"{s}:{d:.1e}" for s, d in sorted(position_differences.items())) +
              f"; pressure over {len(theirs)} steps {pressure_difference:.1e}")
        if sorted(frames) != list(range(0, STEPS + 1, FRAMES)) or len(theirs) != STEPS + 1:
            failures.append(f"{n} ranks: frames {sorted(frames)}, {len(theirs)} pressures")
        worst = max(max(position_differences.values()), pressure_difference)
        if not worst <= TOLERANCE:
            failures.append(f"{n} ranks: difference {worst:.2e} > {TOLERANCE}")
    assert not failures, "\n".join(failures)


if __name__ == "__main__":
    main()
