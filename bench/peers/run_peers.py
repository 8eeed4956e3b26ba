#!/usr/bin/python3
"""Throughput of mcdem against LAMMPS and LIGGGHTS on the same packing with the same model.

One packing from `mcdem pack` (default 10^5 polydisperse glass grains in a box of six walls) is
run for the same number of steps by each code at 1 and 2 workers (mcdem --threads, LAMMPS and
LIGGGHTS MPI ranks), and the script prints particle-steps per second, the ratio of mcdem to each
peer, and what each code's packing looks like at the end, so that the comparison can be seen to
be of the same physics. It skips, saying so, where LAMMPS is absent; CI does not run it.

The model (docs/model.md section 2), and how each code is told it:
  mcdem     Hertz normal force (4/3) E* sqrt(R*) delta^(3/2); viscous damping
            gamma = -2 sqrt(5/6) beta sqrt(S m*), beta = ln e / sqrt(ln^2 e + pi^2), with
            S_n = 2 E* a, S_t = 8 G* a, a = sqrt(R* delta); Mindlin spring with Coulomb cap
            mu |F_n|; walls of the grains' material.
  LIGGGHTS  `pair_style gran model hertz tangential history`, the model mcdem copies: the same
            material properties (E, nu, e, mu) give the same forces, bit for bit in the check.
  LAMMPS    `pair_style granular` with `hertz/material E cor nu`, `damping tsuji` and
            `tangential mindlin k_t x_t mu`. Tsuji damping is eta_n = alpha(cor) sqrt(m* k_n)
            with k_n = (4/3) E* a, and mcdem's gamma_n = 2 sqrt(5/6) (-beta) sqrt(1.5 k_n m*)
            = sqrt(5) (-beta) sqrt(k_n m*): the same dependence on overlap, mass and modulus, so
            the mapping is exact, not the closest one (viscoelastic damping, eta ~ a m*, grows
            with the overlap differently). alpha(cor) is Tsuji's polynomial; the script inverts
            it for alpha = sqrt(5) (-beta(e)) (cor = 0.3667 for e = 0.5). k_t = 8 G* (LAMMPS
            multiplies by a), and the tangential damping x_t eta_n with
            x_t = gamma_t/gamma_n = sqrt(S_t/S_n) = 2 sqrt(G*/E*). This LAMMPS (29 Sep 2021)
            mixes a wall's modulus as E/(2(1-nu)) instead of E/(2(1-nu^2)) and its NULL wall
            k_t wrongly, so the walls get an explicit k_t and a modulus calibrated by a run 0
            of two grains and a wall against the formulas above; the check is printed.
  All       no gravity, no rolling or twisting resistance; the Coulomb cap uses the normal force
            with its damping in all three (LAMMPS rescales spring and damping together when
            sliding, mcdem the spring alone: the two differ only at sliding contacts).
Same time step (half of mcdem's safe bound, 0.1 of the Rayleigh time of the smallest grain),
same neighbour skin (0.1 mean radius; scene key model.skin, LAMMPS `neighbor`), rebuilt when
anything has moved half the skin (`neigh_modify delay 0 every 1 check yes`), same steps.

Timing: LAMMPS' and LIGGGHTS' "Loop time of", which excludes their set-up (neighbour build and
first forces). For mcdem, the "N steps ... in T s" that `mcdem run` prints: its clock starts
after the Simulation is built (neighbour list and first forces) and the step-0 probe row is
written, and stops after the last step, the same span. Every code writes its probes or thermo
output only at step 0 and at the last step. The machine's load average is printed with each
run: on a shared machine the numbers are upper bounds on the time, and ratios from one run are
more telling than absolute rates.

    bench/peers/run_peers.py            # 10^5 grains, 1000 steps, 1 and 2 workers
    bench/peers/run_peers.py --quick    # 10^4 grains, 200 steps: a minute
    bench/peers/run_peers.py --drift 20 # no walls, every grain at one velocity: 20 rebuilds
"""

import argparse
import math
import os
import re
import shutil
import subprocess
import sys
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

# The material of `mcdem pack`'s default (glass beads) and the interactions of the benchmarks.
YOUNGS_MODULUS = 63e9
POISSON_RATIO = 0.22
RESTITUTION = 0.5
FRICTION = 0.5


def effective_moduli(e, nu):
    """E* and G* of two grains (or a grain and a wall) of one material, docs/model.md section 1."""
    e_star = 1.0 / (2.0 * (1.0 - nu * nu) / e)
    g_star = 1.0 / (2.0 * 2.0 * (2.0 - nu) * (1.0 + nu) / e)
    return e_star, g_star


def beta(e):
    log_e = math.log(e)
    return log_e / math.sqrt(log_e * log_e + math.pi * math.pi)


def tsuji_alpha(cor):
    return (1.2728 - 4.2783 * cor + 11.087 * cor**2 - 22.348 * cor**3 + 27.467 * cor**4
            - 18.022 * cor**5 + 4.8218 * cor**6)


def tsuji_cor(restitution):
    """The `cor` whose Tsuji alpha equals mcdem's sqrt(5) (-beta): alpha falls monotonically
    from 1.27 at 0 to 0 at 1, so bisection finds it."""
    target = math.sqrt(5.0) * -beta(restitution)
    if not tsuji_alpha(1.0) <= target <= tsuji_alpha(0.0):
        sys.exit(f"run_peers: restitution {restitution} has no Tsuji equivalent")
    low, high = 0.0, 1.0
    for _ in range(80):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if tsuji_alpha(middle) > target else (low, middle)
    return 0.5 * (low + high)


def run(command, cwd, env=None, log=None):
    started = time.time()
    result = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True)
    if log:
        Path(log).write_text(result.stdout + result.stderr)
    if result.returncode != 0:
        sys.exit(f"run_peers: {' '.join(map(str, command))} failed ({result.returncode}):\n"
                 f"{result.stdout[-2000:]}{result.stderr[-2000:]}")
    return result.stdout, time.time() - started


def read_packing(data):
    """Box bounds, grain count, smallest and mean radius and density of a LAMMPS data file."""
    box, radii, density = {}, [], None
    with open(data) as lines:
        section = None
        for line in lines:
            fields = line.split("#")[0].split()
            if not fields:
                continue
            if fields[0] == "Atoms":
                section = "atoms"
            elif fields[0] == "Velocities":
                break
            elif section is None and len(fields) == 4 and fields[3].endswith("hi"):
                box[fields[2][0]] = (float(fields[0]), float(fields[1]))
            elif section == "atoms":
                radii.append(0.5 * float(fields[2]))
                density = float(fields[3])
    return box, len(radii), min(radii), sum(radii) / len(radii), density


def rayleigh_time(radius, density, e, nu):
    shear = e / (2.0 * (1.0 + nu))
    return math.pi * radius * math.sqrt(density / shear) / (0.1631 * nu + 0.8766)


def drifting_copy(data, to, velocity):
    """The packing of `data` with every grain moving at `velocity` along x: a Velocities section,
    which mcdem and LAMMPS read alike, in place of any the file had."""
    text = Path(data).read_text().split("\nVelocities", 1)[0]
    atoms = text.split("Atoms", 1)[1].split("\n", 1)[1]
    ids = [line.split()[0] for line in atoms.splitlines() if line.split("#")[0].split()]
    rows = "".join(f"{i} {velocity!r} 0.0 0.0 0.0 0.0 0.0\n" for i in ids)
    Path(to).write_text(text.rstrip("\n") + "\n\nVelocities\n\n" + rows)


def mpi_prefix(mpirun, ranks):
    if ranks == 1:
        return []
    root = ["--allow-run-as-root"] if os.geteuid() == 0 else []
    return [mpirun, "-np", str(ranks), "--bind-to", "none", *root]


def serial_env():
    env = dict(os.environ)
    env["OMP_NUM_THREADS"] = "1"
    return env


LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def last_thermo(log):
    """The last thermo row, as a dict by column name, and the loop time."""
    lines = log.splitlines()
    loop = next(LOOP.search(l) for l in lines if LOOP.search(l))
    end = next(k for k, l in enumerate(lines) if LOOP.search(l))
    start = max(k for k in range(end) if lines[k].split()[:1] == ["Step"])
    # LIGGGHTS prints a compute's column without its c_ prefix.
    header = [name.removeprefix("c_") for name in lines[start].split()]
    row = next(lines[k].split() for k in range(end - 1, start, -1)
               if len(lines[k].split()) == len(header))
    return dict(zip(header, map(float, row))), float(loop.group(1))


# --- the model check ------------------------------------------------------------------------

CHECK_DATA = """model check: two grains in contact and one on the x-lo wall

3 atoms
1 atom types

0 0.1 xlo xhi
0 0.1 ylo yhi
0 0.1 zlo zhi

Atoms # sphere

1 1 0.002 {density} 0.05 0.05 0.05
2 1 0.002 {density} 0.05199 0.05 0.05
3 1 0.002 {density} 0.00099 0.02 0.02

Velocities

1 0 0 0 0 0 0
2 -{normal} {tangential} 0 0 0 0
3 -{normal} {tangential} 0 0 0 0
"""
# Grains 2 and 3 overlap their partners by 1e-5 m, approach at 0.01 m/s and slide at 0.02 m/s.
OVERLAP, APPROACH, SLIDING = 1e-5, 0.01, 0.02


def expected_check_forces(density, moving):
    """(normal, tangential) force magnitudes on grains 2 and 3 by docs/model.md section 2 at zero
    spring (a run 0 has not advanced it)."""
    e_star, g_star = effective_moduli(YOUNGS_MODULUS, POISSON_RATIO)
    factor = -2.0 * math.sqrt(5.0 / 6.0) * beta(RESTITUTION)
    mass = density * 4.0 / 3.0 * math.pi * 1e-9
    approach, sliding = (APPROACH, SLIDING) if moving else (0.0, 0.0)
    out = []
    for r_star, m_star in ((0.5e-3, 0.5 * mass), (1e-3, mass)):
        a = math.sqrt(r_star * OVERLAP)
        normal = (4.0 / 3.0 * e_star * a * OVERLAP +
                  factor * math.sqrt(2.0 * e_star * a * m_star) * approach)
        out.append((normal, factor * math.sqrt(8.0 * g_star * a * m_star) * sliding))
    return out


def check_forces(dump):
    forces = {}
    rows = Path(dump).read_text().split("ITEM: ATOMS")[-1].splitlines()[1:]
    for row in rows:
        fields = row.split()
        forces[int(fields[0])] = (abs(float(fields[1])), abs(float(fields[2])))
    return [forces[2], forces[3]]


def lammps_pair_coeffs(wall_modulus):
    e_star, g_star = effective_moduli(YOUNGS_MODULUS, POISSON_RATIO)
    cor = tsuji_cor(RESTITUTION)
    tangential = f"tangential mindlin {8 * g_star!r} {2 * math.sqrt(g_star / e_star)!r} {FRICTION!r}"
    pair = f"hertz/material {YOUNGS_MODULUS!r} {cor!r} {POISSON_RATIO!r} {tangential} damping tsuji"
    wall = f"hertz/material {wall_modulus!r} {cor!r} {POISSON_RATIO!r} {tangential} damping tsuji"
    return pair, wall


def lammps_check_input(wall_modulus, dump):
    pair, wall = lammps_pair_coeffs(wall_modulus)
    return f"""units si
atom_style sphere
boundary f f f
comm_modify vel yes
read_data check.data
pair_style granular
pair_coeff * * {pair}
fix walls all wall/gran granular {wall} xplane 0.0 0.1
fix move all nve/sphere
timestep 1e-8
neighbor 1e-4 bin
dump forces all custom 1 {dump} id fx fy
dump_modify forces format float %.15g
run 0
"""


def liggghts_material():
    return f"""fix m1 all property/global youngsModulus peratomtype {YOUNGS_MODULUS!r}
fix m2 all property/global poissonsRatio peratomtype {POISSON_RATIO!r}
fix m3 all property/global coefficientRestitution peratomtypepair 1 {RESTITUTION!r}
fix m4 all property/global coefficientFriction peratomtypepair 1 {FRICTION!r}
pair_style gran model hertz tangential history
pair_coeff * *
"""


def liggghts_check_input(dump):
    return f"""units si
hard_particles yes
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
read_data check.data
neighbor 1e-4 bin
{liggghts_material()}fix wall all wall/gran model hertz tangential history primitive type 1 xplane 0.0
fix move all nve/sphere
timestep 1e-8
dump forces all custom 1 {dump} id fx fy
dump_modify forces format "%d %.15g %.15g"
run 0
"""


def model_check(work, density, lammps, liggghts):
    """Calibrates LAMMPS' wall modulus on grains at rest (the elastic force is linear in it)
    and returns it, with a line per code on how far its forces on moving grains (elastic,
    damped normal, damped tangential) lie from docs/model.md."""
    folder = work / "check"
    folder.mkdir(parents=True, exist_ok=True)

    def forces(program, text, moving):
        (folder / "check.data").write_text(CHECK_DATA.format(
            density=density, normal=APPROACH if moving else 0.0,
            tangential=SLIDING if moving else 0.0))
        (folder / "check.in").write_text(text)
        run([program, "-in", "check.in", "-log", "none"], folder, serial_env())
        return check_forces(folder / "check.dump")

    def deviation(measured):
        expected = expected_check_forces(density, True)
        return max(abs(m - e) / e for got, want in zip(measured, expected)
                   for m, e in zip(got, want))

    at_rest = forces(lammps, lammps_check_input(YOUNGS_MODULUS, "check.dump"), False)
    wall_modulus = YOUNGS_MODULUS * expected_check_forces(density, False)[1][0] / at_rest[1][0]
    moving = forces(lammps, lammps_check_input(wall_modulus, "check.dump"), True)
    report = [f"LAMMPS    largest relative deviation {deviation(moving):.1e} (the walls' "
              f"modulus given as {wall_modulus:.6g} Pa, E/(1+nu) = "
              f"{YOUNGS_MODULUS / (1 + POISSON_RATIO):.6g})"]
    if liggghts:
        moving = forces(liggghts, liggghts_check_input("check.dump"), True)
        report.append(f"LIGGGHTS  largest relative deviation {deviation(moving):.1e}")
    return wall_modulus, report


# --- the three runs ---------------------------------------------------------------------------

def mcdem_scene(data, box, dt, skin, steps, walled=True):
    walls = ""
    for axis, (low, high) in sorted(box.items()) if walled else ():
        for name, point, sign in ((f"{axis}lo", low, 1.0), (f"{axis}hi", high, -1.0)):
            normal = [sign if axis == a else 0.0 for a in "xyz"]
            position = [point if axis == a else 0.0 for a in "xyz"]
            walls += (f'[[walls]]\nname = "{name}"\npoint = {position}\nnormal = {normal}\n'
                      'material = "glass"\n\n')
    return f"""[model]
damping = true
friction = true
skin = {skin!r}

[[materials]]
name = "glass"
youngs_modulus = {YOUNGS_MODULUS!r}
poisson_ratio = {POISSON_RATIO!r}

[[interactions]]
materials = ["glass", "glass"]
restitution = {RESTITUTION!r}
friction = {FRICTION!r}

[particles]
file = "{data}"
material = "glass"

{walls}[time]
dt = {dt!r}
steps = {steps}

[output]
every = {steps}
probes = ["kinetic_energy", "contacts"{', "walls"' if walled else ""}]
"""


def run_mcdem(mcdem, folder, threads):
    out, _ = run([mcdem, "run", "scene.toml", "--threads", str(threads), "--overwrite", "--out",
                  f"out-{threads}"], folder, log=folder / f"mcdem-{threads}.log")
    seconds = float(re.search(r"steps \(.*\) in ([0-9.eE+-]+) s", out).group(1))
    rows = (folder / f"out-{threads}" / "probes.csv").read_text().splitlines()
    header, last = rows[0].split(","), rows[-1].split(",")
    value = dict(zip(header, map(float, last)))
    summary = tomllib.loads((folder / f"out-{threads}" / "summary.toml").read_text())
    state = {"kinetic": value["kinetic_energy"], "contacts": value["contacts"],
             "neighbour": summary["stages"]["neighbour"]["seconds"],
             "builds": summary["run"]["rebuilds"]}
    if "wall.xlo.fx" in value:  # a walled run
        state["walls"] = {a: abs(value[f"wall.{a}lo.f{a}"]) + abs(value[f"wall.{a}hi.f{a}"])
                          for a in "xyz"}
    return seconds, state


def lammps_input(data, box, dt, skin, steps, wall_modulus, walled=True):
    pair, wall = lammps_pair_coeffs(wall_modulus)
    fixes = "".join(f"fix w{a} all wall/gran granular {wall} {a}plane {box[a][0]!r} {box[a][1]!r}"
                    f" contacts\nvariable f{a} atom abs(f_w{a}[{2 + 'xyz'.index(a)}])\n"
                    f"compute f{a} all reduce sum v_f{a}\ncompute c{a} all reduce sum f_w{a}[1]\n"
                    for a in "xyz") if walled else ""
    walls = " c_cx c_cy c_cz c_fx c_fy c_fz" if walled else ""
    # Without walls the box follows the grains (shrink-wrapped, no closer than the data file's).
    boundary = "f f f" if walled else "m m m"
    return f"""units si
atom_style sphere
boundary {boundary}
comm_modify vel yes
read_data {data}
pair_style granular
pair_coeff * * {pair}
{fixes}fix move all nve/sphere
timestep {dt!r}
neighbor {skin!r} bin
neigh_modify delay 0 every 1 check yes
compute rotation all erotate/sphere
compute contacts all contact/atom
compute pairs all reduce sum c_contacts
thermo_style custom step atoms ke c_rotation c_pairs{walls}
thermo_modify format float %.10g
thermo {steps}
run {steps}
"""


def run_peer(executable, name, mpirun, folder, ranks):
    """Runs LAMMPS or LIGGGHTS on `name`.in with `ranks` MPI ranks: the last thermo row, loop time
    and its neighbour stage (the "Neigh" row of its timing table, average over ranks [s], and the
    builds)."""
    out, _ = run([*mpi_prefix(mpirun, ranks), executable, "-in", f"{name}.in", "-log", "none"],
                 folder, serial_env(), log=folder / f"{name}-{ranks}.log")
    row, seconds = last_thermo(out)
    neigh = re.search(r"^Neigh\s*\|\s*[0-9.eE+-]+\s*\|\s*([0-9.eE+-]+)", out, re.M)
    builds = re.search(r"Neighbor list builds = (\d+)", out)
    neighbour = {"neighbour": float(neigh.group(1)), "builds": int(builds.group(1))} \
        if neigh and builds else {}
    return row, seconds, neighbour


def run_lammps(lammps, mpirun, folder, ranks):
    row, seconds, neighbour = run_peer(lammps, "lammps", mpirun, folder, ranks)
    state = {"kinetic": row["KinEng"] + row["rotation"], "pairs": row["pairs"] / 2,
             "contacts": row["pairs"] / 2, **neighbour}
    if "cx" in row:  # a walled run: its wall contacts count too
        state["contacts"] += row["cx"] + row["cy"] + row["cz"]
        state["walls"] = {a: row[f"f{a}"] for a in "xyz"}
    return seconds, state


def liggghts_input(data, box, dt, skin, steps):
    walls = "".join(f"fix w{a}{side} all wall/gran model hertz tangential history primitive "
                    f"type 1 {a}plane {box[a][k]!r}\n"
                    for a in "xyz" for k, side in ((0, "lo"), (1, "hi")))
    return f"""units si
hard_particles yes
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
read_data {data}
neighbor {skin!r} bin
neigh_modify delay 0
{liggghts_material()}{walls}fix move all nve/sphere
timestep {dt!r}
compute rotation all erotate/sphere
compute contacts all contact/atom
compute pairs all reduce sum c_contacts
thermo_style custom step atoms ke c_rotation c_pairs
thermo_modify format float %.10g
thermo {steps}
run {steps}
"""


def run_liggghts(liggghts, mpirun, folder, ranks):
    row, seconds, neighbour = run_peer(liggghts, "liggghts", mpirun, folder, ranks)
    return seconds, {"kinetic": row["KinEng"] + row["rotation"], "pairs": row["pairs"] / 2,
                     **neighbour}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--grains", type=int, default=100000)
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--quick", action="store_true", help="10^4 grains, 200 steps")
    parser.add_argument("--workers", default="1,2", help="comma-separated worker counts")
    parser.add_argument("--repeats", type=int, default=1,
                        help="rounds of the interleaved runs; the tables give each code's "
                             "median (the lower one of an even count)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--mcdem", default=str(ROOT / "build" / "mcdem"))
    parser.add_argument("--lammps", default="/usr/bin/lmp")
    parser.add_argument("--liggghts", default="/usr/bin/liggghts")
    parser.add_argument("--mpirun", default="/usr/bin/mpirun")
    parser.add_argument("--no-liggghts", action="store_true")
    parser.add_argument("--drift", type=float, metavar="REBUILDS",
                        help="take the walls away and give every grain one velocity along x, "
                             "so that each code rebuilds its list about REBUILDS times: the "
                             "neighbour stages on the same run (LAMMPS only)")
    parser.add_argument("--work", default=str(ROOT / "out" / "peers"),
                        help="folder for the packing, inputs and logs")
    args = parser.parse_args()
    if args.quick:
        args.grains, args.steps = 10000, 200
    workers = [int(w) for w in args.workers.split(",")]

    lammps = shutil.which(args.lammps)
    if not lammps:
        print(f"run_peers: skipped, LAMMPS ({args.lammps}) is not installed")
        return 0
    liggghts = None if args.no_liggghts or args.drift else shutil.which(args.liggghts)
    if not liggghts and not args.no_liggghts:
        print(f"run_peers: LIGGGHTS ({args.liggghts}) is not installed; LAMMPS only")
    if max(workers) > 1 and not shutil.which(args.mpirun):
        sys.exit(f"run_peers: {args.mpirun} is needed for more than one rank")
    mcdem = Path(args.mcdem).resolve()
    if not mcdem.exists():
        sys.exit(f"run_peers: no mcdem at {mcdem} (build it, or give --mcdem)")

    work = Path(args.work).resolve()
    folder = work / f"{args.grains}-seed{args.seed}"
    folder.mkdir(parents=True, exist_ok=True)
    data = folder / "packing.data"
    if not data.exists():
        print(f"packing {args.grains} grains with mcdem pack ...", flush=True)
        _, seconds = run([mcdem, "pack", "--count", str(args.grains), "--seed", str(args.seed),
                          "-o", "packing.data.part"], folder, log=folder / "pack.log")
        os.replace(folder / "packing.data.part", data)
        # The scene mcdem pack writes beside its file; this script writes its own (scene.toml).
        (folder / "packing.data.toml").unlink(missing_ok=True)
        summary = (folder / "pack.log").read_text().splitlines()
        print(f"  {seconds:.0f} s")
        for line in summary:
            if line.startswith(("solid fraction", "coordination", "overlap", "settled")):
                print("  " + line)
    box, count, smallest, mean, density = read_packing(data)
    dt = 0.5 * 0.2 * rayleigh_time(smallest, density, YOUNGS_MODULUS, POISSON_RATIO)
    skin = 0.1 * mean
    # A rebuild each time the grains have moved half the skin.
    drift = None if args.drift is None else args.drift * 0.5 * skin / (args.steps * dt)

    wall_modulus, check = model_check(work, density, lammps, liggghts)
    print(f"\n{count} grains, {args.steps} steps of {dt:.4g} s, skin {skin:.4g} m, "
          f"e = {RESTITUTION}, mu = {FRICTION}, glass E = {YOUNGS_MODULUS:.3g} Pa, "
          f"nu = {POISSON_RATIO}")
    print("model check, one grain pair and one grain on a wall against docs/model.md:")
    for line in check:
        print("  " + line)

    runs_on = "packing.data"
    if drift is not None:
        print(f"no walls, every grain drifting at {drift:.4g} m/s along x")
        runs_on = "drifting.data"
        drifting_copy(data, folder / runs_on, drift)
    (folder / "scene.toml").write_text(mcdem_scene(runs_on, box, dt, skin, args.steps,
                                                   drift is None))
    (folder / "lammps.in").write_text(lammps_input(runs_on, box, dt, skin, args.steps,
                                                   wall_modulus, drift is None))
    (folder / "liggghts.in").write_text(liggghts_input("packing.data", box, dt, skin, args.steps))

    # On a shared machine a code's speed drifts by tens of percent within minutes: the codes run
    # interleaved, round after round, and each code's median round is the one reported.
    runs = {}
    for w in workers:
        codes = [("mcdem", lambda: run_mcdem(mcdem, folder, w)),
                 ("LAMMPS", lambda: run_lammps(lammps, args.mpirun, folder, w))]
        if liggghts:
            codes.append(("LIGGGHTS", lambda: run_liggghts(liggghts, args.mpirun, folder, w)))
        for round_number in range(1, args.repeats + 1):
            for name, go in codes:
                load = os.getloadavg()[0]
                seconds, state = go()
                runs.setdefault((name, w), []).append((seconds, state, load))
                label = f" round {round_number}" if args.repeats > 1 else ""
                print(f"  {name:9s} {w} worker{'s' if w > 1 else ' '}{label}: {seconds:8.2f} s "
                      f"(load average {load:.2f} before)", flush=True)
    results = {key: sorted(rounds, key=lambda r: r[0])[(len(rounds) - 1) // 2]
               for key, rounds in runs.items()}

    median = f", median of {args.repeats} rounds" if args.repeats > 1 else ""
    print(f"\nthroughput, {count} grains x {args.steps} steps{median} "
          "(particle-steps per second; ratio = mcdem / peer):")
    print(f"  {'code':9s} {'workers':>7s} {'loop [s]':>9s} {'particle-steps/s':>17s} "
          f"{'mcdem / this':>13s} {'load':>5s}")
    for (name, w), (seconds, _, load) in results.items():
        rate = count * args.steps / seconds
        mine = count * args.steps / results[("mcdem", w)][0]
        print(f"  {name:9s} {w:7d} {seconds:9.2f} {rate:17.4g} {mine / rate:13.2f} {load:5.2f}")

    print("\nneighbour stage of the same rounds (mcdem: summary.toml's stages.neighbour, the "
          "displacement checks included; the peers: the Neigh row of their timing table):")
    print(f"  {'code':9s} {'workers':>7s} {'neighbour [s]':>14s} {'builds':>7s} "
          f"{'ms per build':>13s} {'of the loop':>12s}")
    for (name, w), (seconds, state, _) in results.items():
        if "neighbour" in state:
            per_build = (f"{1e3 * state['neighbour'] / state['builds']:13.1f}" if state["builds"]
                         else f"{'-':>13s}")
            print(f"  {name:9s} {w:7d} {state['neighbour']:14.3f} {state['builds']:7d} "
                  f"{per_build} {100 * state['neighbour'] / seconds:11.1f}%")

    print(f"\nthe packing after {args.steps} steps, one worker (a settled packing should stay "
          "as it started, in every code):")
    print(f"  {'code':9s} {'contacts':>9s} {'pairs':>9s} {'kinetic [J]':>12s} "
          f"{'wall load x, y, z [N] (both walls)':>36s}")
    for name in ("mcdem", "LAMMPS", "LIGGGHTS"):
        if (name, workers[0]) not in results:
            continue
        s = results[(name, workers[0])][1]
        contacts = f"{s['contacts']:9.0f}" if "contacts" in s else f"{'-':>9s}"
        pairs = f"{s['pairs']:9.0f}" if "pairs" in s else f"{'-':>9s}"
        walls = (", ".join(f"{s['walls'][a]:.5g}" for a in "xyz") if "walls" in s else "-")
        print(f"  {name:9s} {contacts} {pairs} {s['kinetic']:12.4g} {walls:>36s}")
    print(f"\ninputs and logs in {folder}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
