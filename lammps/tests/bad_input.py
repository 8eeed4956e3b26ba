#!/usr/bin/python3
"""Bad input in a deck stops lmp_mcdem with LAMMPS' usual error (error->all: "ERROR: ..." and
exit status 1 on every rank), a message that says what is wrong, and never a crash (a signal).
Usage: bad_input.py LMP_MCDEM DATA WORK_FOLDER
"""
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
from lammps_runs import run_lammps  # noqa: E402

GOOD_PAIR = """pair_style mcdem normal hertz damping restitution tangential mindlin
pair_coeff 1 1 youngs_modulus 23.3e3 poisson_ratio 0.5 restitution 0.95 friction 0.03
pair_coeff 2 2 youngs_modulus 50e6 poisson_ratio 0.5"""

# (name, the deck's pair and fix lines, a fragment the error must hold)
CASES = [
    ("missing Poisson ratio",
     GOOD_PAIR.replace("youngs_modulus 50e6 poisson_ratio 0.5", "youngs_modulus 50e6"),
     "a material needs both youngs_modulus and poisson_ratio; 2 2 gives only youngs_modulus"),
    ("keyword without its value",
     GOOD_PAIR.replace("friction 0.03", "friction"), "'friction' needs a value"),
    ("unknown normal law", GOOD_PAIR.replace("normal hertz", "normal hertzian"),
     'the normal law "hertzian" is not one of "hertz", "hooke", "walton_braun"'),
    ("unknown pair_style keyword", GOOD_PAIR.replace("tangential mindlin", "colour red"),
     "unknown keyword 'colour'"),
    ("unknown pair_coeff keyword", GOOD_PAIR.replace("friction 0.03", "stickiness 0.03"),
     "unknown keyword 'stickiness'"),
    ("Hooke without its spring", GOOD_PAIR.replace("normal hertz", "normal hooke"),
     "the hooke normal law needs stiffness [N/m]"),
    ("a law with per-contact state",
     GOOD_PAIR.replace("normal hertz", "normal walton_braun loading_stiffness 1 "
                                       "unloading_stiffness 2"),
     "keeps a value per contact"),
    ("rolling without tangential",
     GOOD_PAIR.replace("tangential mindlin", "tangential none rolling constant_torque"),
     "rolling"),
    ("a type without a material",
     GOOD_PAIR.replace("pair_coeff 2 2 youngs_modulus 50e6 poisson_ratio 0.5",
                       "pair_coeff 2 2 restitution 0.9"),
     "atom type 2 has no material: give it youngs_modulus and poisson_ratio with pair_coeff 2 2"),
    ("a type without any coefficient",
     GOOD_PAIR.replace("pair_coeff 2 2 youngs_modulus 50e6 poisson_ratio 0.5", ""),
     "All pair coeffs are not set"),
    ("restitution out of range", GOOD_PAIR.replace("restitution 0.95", "restitution 1.5"),
     "restitution must lie in (0, 1]"),
    ("an unknown coupling", GOOD_PAIR.replace("tangential mindlin",
                                              "tangential mindlin overlap induced coupling sideways"),
     "coupling is lagged or iterated, not 'sideways'"),
    ("an unknown overlap source", GOOD_PAIR.replace("tangential mindlin",
                                                    "tangential mindlin overlap inducted"),
     'the overlap law "inducted" is not one of'),
    ("no room for a grain's contacts",
     GOOD_PAIR.replace("tangential mindlin", "tangential mindlin overlap induced gap 1e-3 "
                                             "contacts_per_grain 1"),
     "candidate contacts; raise pair_style mcdem contacts_per_grain"),
    ("a wall without pair mcdem",
     "pair_style granular\npair_coeff * * hertz/material 1e4 0.9 0.3 tangential linear_nohistory 0 0\n"
     "fix floor all mcdem/wall type 2 point 0 0 0 normal 0 0 1",
     "fix mcdem/wall: needs pair_style mcdem"),
    ("a wall without a normal", GOOD_PAIR + "\nfix floor all mcdem/wall type 2 point 0 0 0",
     "give the wall's normal"),
    ("a wall program out of order",
     GOOD_PAIR + "\nfix top all mcdem/wall type 2 normal 0 0 -1 program 0 0 0 1 0 0 0 2 0 0 0 3",
     "times must increase strictly"),
]


def deck(data, lines):
    return f"""units si
atom_style sphere
boundary f f f
comm_modify vel yes
read_data {data}
{lines}
fix integrate all nve/sphere
timestep 1e-5
run 1
"""


def main():
    launcher, data, work = sys.argv[1:4]
    failures = []
    for k, (name, lines, expected) in enumerate(CASES):
        ranks = 2 if k % 2 else 1  # error->all must end every rank, not only the first
        folder = os.path.join(work, f"case-{k}")
        done = run_lammps(launcher, deck(data, lines), folder, ranks, check=False)
        log = open(os.path.join(folder, "log.lammps")).read()
        error = next((line for line in log.split("\n") if line.startswith("ERROR")), "")
        print(f"{name} ({ranks} rank(s)): exit {done.returncode}: {error}")
        if done.returncode != 1:
            failures.append(f"{name}: exit status {done.returncode}, not 1\n{done.stderr[-2000:]}")
        elif expected not in error:
            failures.append(f"{name}: the error does not say {expected!r}:\n{error or log[-2000:]}")
    assert not failures, "\n\n".join(failures)


if __name__ == "__main__":
    main()
