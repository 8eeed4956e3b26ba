#!/usr/bin/python3
"""pair_style mcdem against LAMMPS' own pair_style granular (hertz/material, damping tsuji,
tangential mindlin) on the hydrogel packing: the forces and torques of both on every grain at
the set-up evaluation and the first step agree to 1e-12 of the largest. That covers the Hertz
force, its damping, the tangential damping (set-up, springs at 0) and the Mindlin stiffness
(step 1, springs dt v_t).

Where the two define the model differently, the deck of granular is given the values that make
the definitions meet, and the test says which:
- damping: granular's tsuji takes the restitution through Tsuji's polynomial α(e) and scales it
  by √(m* k) with k = (4/3) E* a; mcdem takes −2√(5/6) β(e) times √(m* S_n) with S_n = 2 E* a.
  granular gets the restitution e_L with α(e_L) = −2√(5/6) β(e) √(3/2), solved below.
- tangential damping: granular's is x_γ times the normal one; mcdem's is the same factor times
  √(m* S_t) with S_t = 8 G* a, so x_γ = √(S_t / S_n) = √(4 G* / E*).
- tangential velocity: granular takes the spin's lever as the radius r, mcdem as r − δ/2 (the
  torque both take at r − δ/2). The grains therefore do not spin here (fix nve, not nve/sphere):
  with spin the two differ by δ/2 ω, a definition, not rounding.
- sliding: a contact past the Coulomb limit with a spring of 0 (the set-up's) gets no tangential
  force from granular and μ|F_n| from mcdem; a sliding spring is reset to −(μ|F_n| t + γ_t v_t)/k
  by granular and scaled to |k ξ| = μ|F_n| by mcdem. μ = 0.3 keeps every contact here sticking.
- the spring's turn into the tangent plane: granular skips it while |ξ·n| k < 1e-10 μ|F_n|,
  mcdem always turns it; from step 2 on the forces differ by about 1e-10 of the largest.
Usage: granular_agreement.py LMP_MCDEM DATA WORK_FOLDER
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
from lammps_runs import read_dump, run_lammps  # noqa: E402

YOUNGS, POISSON, RESTITUTION, FRICTION = 23.3e3, 0.5, 0.95, 0.3
STEPS = 1
# Each contact's force is the same expression in a different order on either side, ~1e-16 of
# the force; a grain sums about six, and three steps of the same forces move the grains by
# amounts whose effect on the forces stays below that: 1e-12 leaves three orders of margin,
# while any difference of definition (a factor in a stiffness or damping) is 1e-3 or more.
TOLERANCE = 1e-12


def tsuji_polynomial(e):
    """granular's α(e), term by term in its own order (pair_granular.cpp's coeff())."""
    return (1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * e * e * e + 27.467 * e**4
            - 18.022 * e**5 + 4.8218 * e**6)


def granular_restitution(e):
    """The restitution whose α gives granular mcdem's damping coefficient for e."""
    log_e = math.log(e)
    beta = log_e / math.sqrt(log_e * log_e + math.pi * math.pi)
    target = -2.0 * math.sqrt(5.0 / 6.0) * beta * math.sqrt(1.5)
    lo, hi = 0.5, 1.0  # α decreases through this interval
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if tsuji_polynomial(mid) > target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def deck(pair_lines, data):
    return f"""units si
atom_style sphere
atom_modify map array
boundary f f f
newton on
comm_modify vel yes
read_data {data}
{pair_lines}
neighbor 0.001 bin
neigh_modify delay 0 every 1 check yes
# Translation only: the spins stay 0 (the module's docstring says why).
fix integrate all nve
timestep 1e-5
dump forces all custom 1 forces.dump id fx fy fz tqx tqy tqz
dump_modify forces sort id format float %.17g
run {STEPS}
"""


def main():
    launcher, data, work = sys.argv[1:4]
    e_granular = granular_restitution(RESTITUTION)
    shear_over_normal = (1 - POISSON * POISSON) / (2 * (2 - POISSON) * (1 + POISSON))  # G*/E*
    damping_ratio = math.sqrt(4.0 * shear_over_normal)
    mcdem_pair = f"""pair_style mcdem normal hertz damping restitution tangential mindlin
pair_coeff * * youngs_modulus {YOUNGS!r} poisson_ratio {POISSON!r} restitution {RESTITUTION!r} friction {FRICTION!r}"""
    granular_pair = f"""pair_style granular
pair_coeff * * hertz/material {YOUNGS!r} {e_granular!r} {POISSON!r} damping tsuji tangential mindlin NULL {damping_ratio!r} {FRICTION!r}"""
    run_lammps(launcher, deck(mcdem_pair, data), os.path.join(work, "mcdem"))
    run_lammps(launcher, deck(granular_pair, data), os.path.join(work, "granular"))
    ours = read_dump(os.path.join(work, "mcdem", "forces.dump"))
    theirs = read_dump(os.path.join(work, "granular", "forces.dump"))
    worst = 0.0
    for step in range(STEPS + 1):
        for kind in (("fx", "fy", "fz"), ("tqx", "tqy", "tqz")):
            a = list(zip(*(ours[step][c] for c in kind)))
            b = list(zip(*(theirs[step][c] for c in kind)))
            scale = max(math.dist(v, (0, 0, 0)) for v in b)
            assert scale > 0.0, f"no {kind[0]} at step {step}: the packing has no contacts"
            difference = max(math.dist(u, v) for u, v in zip(a, b)) / scale
            worst = max(worst, difference)
            print(f"step {step} {kind[0][:-1]}: largest difference {difference:.2e} of the largest")
            assert difference <= TOLERANCE, f"step {step}: {kind} differ by {difference:.3e}"
    print(f"granular restitution for e = {RESTITUTION}: {e_granular!r}; x_gamma,t = {damping_ratio!r}")
    print(f"agreement: {worst:.2e} (tolerance {TOLERANCE})")


if __name__ == "__main__":
    main()
