#!/usr/bin/python3
"""The speed of pair_style mcdem against LAMMPS' own pair_style granular (hertz/material, damping
tsuji, tangential mindlin, with the coefficients that make the two the same model, as
lammps/tests/granular_agreement.py maps them) on one periodic packing from `mcdem pack`, at the
given rank counts: the loop time of each, best of the repetitions, and their ratio; with
--multi-contact also pair mcdem's multiple-contact model (γ = 1.125, gap 0.05 r̄), lagged and
iterated, and its cost over the classical model inside LAMMPS.

    lammps/speed.py --mcdem build-lammps/mcdem --launcher build-lammps/lammps/lmp_mcdem \
        [--count 100000] [--steps 500] [--ranks 1 2] [--repeats 3] [--multi-contact] [--work DIR]

With --weak, the packing grows with the ranks (count grains a rank): the weak-scaling series,
ready for a machine with more cores than this one; --figure PATH draws each pair's time per step
against the ranks (needs matplotlib).
"""
import argparse
import math
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "tests"))
from granular_agreement import granular_restitution  # noqa: E402
from lammps_runs import run_lammps  # noqa: E402

YOUNGS, POISSON, RESTITUTION, FRICTION = 63e9, 0.22, 0.1, 0.5  # mcdem pack's glass, as settled
DT = 1.7e-7


def pairs(multi_contact):
    shear_over_normal = (1 - POISSON * POISSON) / (2 * (2 - POISSON) * (1 + POISSON))
    coefficients = (f"pair_coeff 1 1 youngs_modulus {YOUNGS!r} poisson_ratio {POISSON!r} "
                    f"restitution {RESTITUTION!r} friction {FRICTION!r}")
    chosen = {
        "mcdem": "pair_style mcdem normal hertz damping restitution tangential mindlin\n"
                 + coefficients,
        "granular": "pair_style granular\n"
                    f"pair_coeff * * hertz/material {YOUNGS!r} "
                    f"{granular_restitution(RESTITUTION)!r} {POISSON!r} damping tsuji "
                    f"tangential mindlin NULL {math.sqrt(4 * shear_over_normal)!r} {FRICTION!r}",
    }
    if multi_contact:
        for coupling in ("lagged", "iterated"):
            chosen[coupling] = ("pair_style mcdem normal hertz damping restitution tangential "
                                f"mindlin overlap induced geometric_factor 1.125 coupling "
                                f"{coupling}\n" + coefficients)
    return chosen


def deck(data, pair, steps):
    return f"""units si
atom_style sphere
boundary p p p
newton on
comm_modify vel yes
read_data {data}
{pair}
neighbor 1e-4 bin
neigh_modify delay 0 every 1 check yes
fix integrate all nve/sphere
timestep {DT!r}
thermo {steps}
run {steps}
"""


def loop_time(folder):
    log = open(os.path.join(folder, "log.lammps")).read()
    return float(re.search(r"Loop time of ([0-9.eE+-]+)", log).group(1))


def packing(mcdem, work, count):
    data = os.path.join(work, f"periodic-{count}.data")
    if not os.path.exists(data):
        subprocess.run([mcdem, "pack", "--count", str(count), "--seed", "1", "--periodic", "-o",
                        data], check=True, capture_output=True)
    return data


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--mcdem", required=True)
    parser.add_argument("--launcher", required=True)
    parser.add_argument("--count", type=int, default=100000)
    parser.add_argument("--steps", type=int, default=500)
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--weak", action="store_true")
    parser.add_argument("--multi-contact", action="store_true")
    parser.add_argument("--figure")
    parser.add_argument("--work", default="out/lammps-speed")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    header = "| ranks | grains | pair mcdem [s] | pair granular [s] | granular / mcdem |"
    if args.multi_contact:
        header += " lagged [s] | lagged / mcdem | iterated [s] | iterated / mcdem |"
    print(header)
    print("|---" * header.count(" | ") + "|---|")
    series = {}
    for n in args.ranks:
        count = args.count * n if args.weak else args.count
        data = packing(args.mcdem, args.work, count)
        best = {}
        for name, pair in pairs(args.multi_contact).items():
            folder = os.path.join(args.work, f"{name}-{count}-{n}")
            times = []
            for _ in range(args.repeats):
                run_lammps(args.launcher, deck(data, pair, args.steps), folder, n)
                times.append(loop_time(folder))
            best[name] = min(times)
            series.setdefault(name, []).append((n, best[name] / args.steps))
        row = (f"| {n} | {count} | {best['mcdem']:.3f} | {best['granular']:.3f} | "
               f"{best['granular'] / best['mcdem']:.2f} |")
        if args.multi_contact:
            for coupling in ("lagged", "iterated"):
                row += f" {best[coupling]:.3f} | {best[coupling] / best['mcdem']:.2f} |"
        print(row, flush=True)
    if args.figure:
        draw(series, args, args.figure)


def draw(series, args, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    labels = {"mcdem": "pair mcdem", "granular": "pair granular (the same model)",
              "lagged": "pair mcdem, multiple-contact lagged",
              "iterated": "pair mcdem, multiple-contact iterated"}
    fig, ax = plt.subplots(figsize=(6, 4))
    for name, points in series.items():
        ax.plot([n for n, _ in points], [1e3 * t for _, t in points], "o-", label=labels[name])
    ax.set_xlabel("MPI ranks")
    ax.set_ylabel("LAMMPS loop time per step [ms]")
    ax.set_xticks(args.ranks)
    ax.set_ylim(bottom=0)
    what = f"{args.count} grains a rank" if args.weak else f"{args.count} grains"
    ax.set_title(f"lmp_mcdem, periodic glass packing, {what}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
