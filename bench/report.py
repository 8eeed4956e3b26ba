#!/usr/bin/python3
"""Runs mcdem's benchmarks and writes their tables to docs/performance.md.

    bench/report.py [--quick] [--build DIR] [--out FILE] [--sizes] [--peers]

Runs, in this order: the hydrogel reference case with both models (`build/mcdem run`), the stage
benchmarks (`build/bench/mcdem_stages`), the multiple-contact model against the classical step
(`build/bench/multi_contact_cost`), the machine's bounds (`build/bench/machine_bounds`), with
--sizes the grain-step against the packing's size (bench/grain_step_by_size.py) and, with
--peers and LAMMPS installed, the comparison with LAMMPS and LIGGGHTS (bench/peers/run_peers.py).
Every table names its command, and the page names the commit, date and machine.

--quick runs each benchmark briefly (10^4 grains, one repetition, the hydrogel scenes cut to
2000 steps) to check that the script and the benchmarks work; its numbers are not for quoting,
so it writes out/performance-quick.md unless --out says otherwise.
"""
import argparse
import datetime
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "cases" / "hydrogel-compression"

# The comparison with LAMMPS and LIGGGHTS needs both codes installed; where they are not, the page
# carries the last run of the same command, with the commit and date it was run at.
PEERS_LAST_RUN = """\
Last run: `bench/peers/run_peers.py --repeats 3`, with the code of commit 1acd24b, 2026-12-24, on 2
cores of an AMD EPYC (AVX-512, 24 GiB), quiet (load average 0.4–1.4), LAMMPS (29 Sep 2021) from
Debian 12 (LIGGGHTS was not installed for this run; its last figures, commit feb7a16 on
2026-12-17 on a shared machine: mcdem 2.17 and 2.42 times as fast at one worker); 10⁵
glass beads from `mcdem pack`, 1000 steps, the same Hertz–Mindlin model with Tsuji damping and
tangential history in both codes, the same dt and skin; each code's own loop time, the codes
interleaved, median of three rounds (the rounds of each code within 2 %).

| code | workers | loop time [s] | particle-steps/s | mcdem is faster by |
|---|---|---|---|---|
| mcdem | 1 thread | 9.37 | 10.7 M | – |
| LAMMPS | 1 rank | 20.64 | 4.8 M | **2.20** |
| mcdem | 2 threads | 5.03 | 19.9 M | – |
| LAMMPS | 2 ranks | 10.80 | 9.3 M | 2.15 |

Neither code rebuilt its neighbour list in the 1000 steps of this settled packing, so the ratio
is of the contact forces and the integration alone. Both end in the same state: 301 494 contacts
in mcdem against 301 490 in LAMMPS, kinetic energies within 0.2 %, wall loads equal to five digits.
"""

PEERS_DRIFT_LAST_RUN = """\
### The neighbour stage on a run that rebuilds

Last run: `bench/peers/run_peers.py --drift 20 --repeats 3`, with the code of commit 951354f,
2026-12-24, on the same machine (load average 1.0–1.3), LAMMPS only: the packing above without
its walls and every grain moving at 11.7 m/s along x (a Velocities section of the data file), so
that both codes rebuild their lists 31 times in the 1000 steps of the same run. Freed of its walls
the packing spreads: 14 337 contacts in mcdem against 14 152 in LAMMPS at the end (from about 3·10⁵),
kinetic energies equal to four digits. mcdem's neighbour stage is `summary.toml`'s
`stages.neighbour`, its displacement checks every step included; LAMMPS' is the Neigh row of its
timing table.

| code | workers | neighbour stage [s] | builds | ms per build | share of the loop |
|---|---|---|---|---|---|
| mcdem | 1 thread | 1.695 | 31 | 54.7 | 19.2 % |
| LAMMPS | 1 rank | 1.065 | 31 | 34.3 | 6.8 % |
| mcdem | 2 threads | 1.134 | 31 | 36.6 | 23.0 % |
| LAMMPS | 2 ranks | 0.537 | 31 | 17.3 | 6.9 % |

A rebuild costs mcdem 1.6 times LAMMPS' on one worker and 2.1 times on two; the loop as a whole
is still 1.78 and 1.58 times as fast. Of mcdem's rebuild, timed phase by phase on the one-thread
run (a measurement only): the cell grid and the Verlet rows 26 ms, the carrying of the springs
to the new list 23 ms (`ContactState::release` 10 ms, `rebuild` with the items 13 ms), the
space-filling reorder 4 ms; on two threads 17, 16 and 3 ms. A quarter of LAMMPS' time, 9 ms a
build, would take rows that test each pair once, as LAMMPS' half list does, and a carry that
writes less fresh memory: stores into newly mapped pages are about a third of its samples under
`perf`, and it runs at 19 times its streaming bound (`contact_history_carry` in the stage
tables).
"""

# The grain-step against the packing's size packs 10⁶ grains (two minutes and more): run with
# --sizes; otherwise the page carries the last run of the same command.
SIZES_LAST_RUN = """\
Last run: `bench/grain_step_by_size.py`, with the code of commit 1acd24b, 2026-12-24, on the same
machine (load average 1.1 before it): settled packings from `mcdem pack --seed 1`, at rest, the scene `mcdem pack`
writes, `mcdem run --threads 1`, fastest of three.

| grains | steps | particle-steps/s | contact forces [ns a grain-step] | integration [ns a grain-step] | rebuilds |
|---|---|---|---|---|---|
| 10000 | 4000 | 12.12 M | 76.4 | 5.1 | 0 |
| 100000 | 400 | 10.45 M | 89.9 | 4.2 | 0 |
| 1000000 | 100 | 8.02 M | 108.0 | 10.3 | 0 |

Fastest over slowest: 1.51. The integration stage (the kicks, the drift and the stability check)
streams 472 bytes a grain, 11–12 ns at the streaming rates this machine has measured (43.4 and
38.8 GB/s, the table above): at 10⁶ grains it runs at that bound (10.3 ns), from memory; at 10⁴
and 10⁵ its arrays come partly from the caches. The contact forces
(totalling the loads on the walls included) grow by 41 % from 10⁴ to 10⁶ grains: their loads of
each partner's values, which the caches hold for the smaller packings, wait on memory. That
latency, not arithmetic, is what bounds the ratio.
"""

CHOICES = """\
## Choices in the contact batch

What the comments of `kernel/contact_batch.hpp` and `.cpp` rest on, each timed in alternating
runs against the other choice:

- The classical items read their two grains' values from copies made in item order by scalar
  passes (`KeptPairs`): AMD's Zen 4 cores take longer over a vector gather than over the same
  scalar loads. For the multiple-contact items the same copies measured slower
  (`multi_contact_cost`, lagged), so they gather.
- The inverse masses are copied with the velocities even when no damping reads them: friction
  without damping copying none measured no faster (`mcdem_stages`,
  `contact_forces/hertz_mindlin` at 10⁵ grains).
- The multiple-contact partners are prefetched for the whole batch at once, not a distance
  ahead: the lagged step of `multi_contact_cost` at 10⁵ grains about 5 % faster, the same at
  10⁴. For the classical scalar passes this shape measured slower.
- With one material the law's loop reads the pair constants once, before the loop, not at
  index 0 in every item: read in the loop they kept GCC from vectorising it for the
  multiple-contact model with rolling resistance (and Walton–Braun with friction and rolling),
  9 of the 80 compiled loops, which then ran scalar at the same bits. Vectorised,
  `contact_forces/multi_contact_lagged` at 10⁴ grains took 2.72–2.75 against 3.32–3.39 ms.
  `tools/check_vector_loops.py` (the `vector_loops` test of an AVX-512 build) fails when any
  compiled loop of the force stages has no more packed than scalar arithmetic instructions. For
  AVX2 (`-march=x86-64-v3`) the same models' loops for several materials, which gather the pair
  constants, compile to scalar code.

## Choices in the contact blocks

- From 8192 grains on, the blocks' count is a multiple of eight (`tuning::contact_block_multiple`)
  and their size follows from it, about 2048 grains (`ContactBlocks`,
  `kernel/contact_blocks.hpp`); below, blocks of 2048. The schedule is static, so a count that
  two, four or eight threads divide evenly shares the pairs out evenly: 10⁴ grains had five
  blocks, three for one thread and two for the other. `step/hertz_mindlin` at 10⁴ grains on two
  threads 0.540–0.551 against 0.612–0.626 ms, one thread the same; at 10⁵ grains, where 49
  blocks of 2048 split 25 and 24, the same (5.10–5.26 against 5.12–5.27 ms). The cut still
  follows from the grain count alone, so every thread count gives the same bits, but it moves
  a run's bits from before (below 10⁻¹³ relative in a 10⁵-grain run's probes), and a checkpoint
  records the block size its springs are laid out by.
- A row's loops find its block once, not per entry: tested per entry through the cut, the
  division made the contact history's carry slower (22.5–23.1 against 21.2–21.8 ms at 10⁵
  grains). Once a row the carry measures 21.5–22.2 against 20.6–21.5 ms with blocks of 2048.

## Choices in the neighbour rows

What `kernel/neighbor_list.cpp` rests on, each timed in alternating runs against the other choice
(`neighbor_list_build`):

- The rows are built cell by cell, not grain by grain: a cell's 27-cell stencil is copied once
  into one contiguous run (coordinates, radii and grain indices, neighbouring cells along x that
  follow each other in memory as one piece), and every grain of the cell tests the whole run in
  one vector loop. Grain by grain, each test read its candidate through the grid's index and the
  loops ran over a cell's two or three grains at a time. Rows about twice as fast: 4.1 against
  8.4 ms of CPU time a build at 10⁴ grains, 50–61 against 92–113 ms at 10⁵ (one thread, three
  alternating rounds on a machine shared with other jobs).
- The copy is a plain loop: a library copy per array and run was slower than the tests it fed.
- One pass: the cells are taken in chunks of 512 (`tuning::neighbor_chunk_cells`), each thread
  writes its chunks' rows to a buffer of its own as it tests them, and the rows are copied into
  place once every row's length is known. A count pass and a fill pass each copied every stencil
  and tested every candidate. 34.2–34.3 against 47.5–48.9 ms a build at 10⁵ grains on one
  thread, 20.4–20.7 against 26.6 ms on two, 2.9 against 4.1 ms at 10⁴ (alternating rounds). The
  buffers hold one more copy of the new rows while they are made, 4 bytes an entry, with the
  stencil copies freed by then; the peak through rebuilds at 10⁶ grains is unchanged, 430 bytes
  a grain (`memory_per_grain 1000000 2`), and its six steps with two rebuilds took 1.4–2.1
  against 2.4 s.
- One buffer a thread, reserved for 16 entries a grain, not one a chunk: a chunk's buffer of a
  few tens of kB came from the heap, which kept it resident once freed, and the peak at 10⁶
  grains rose to 474 bytes a grain. Giving the free heap back after each build instead
  (`malloc_trim`) cost more than the one pass saved.
- A row of at most 32 partners goes into index order by each partner's rank among them, counted
  in vector loops without branches, instead of a sort, whose comparisons mispredict on rows of
  eight: 28.6–29.5 against 30.9–31.9 ms a build at 10⁵ grains (three alternating rounds). Longer
  rows, a large grain's, are sorted: the counts grow as the square of the row.
- The stencil's kept flags are 32-bit, as wide as the grain indices the compaction reads beside
  them, not bytes: with the carried springs' test for set bits made word by word, the neighbour
  stage of the drifting run below (`run_peers.py --drift 20`) 1.86 against 1.97 s.

## Choices in the rebuild's memory and carry

- A mapped array's tail, the part past its last whole 2 MiB page, is made resident in one call
  (`madvise` with `MADV_POPULATE_WRITE`, `kernel/mapped_arrays.cpp`) instead of a fault per
  4 KiB page: the drifting run took 47.6 thousand page faults, 18.6 thousand after; its neighbour
  stage 1.74–1.76 against 1.85–1.91 s on one thread, and `memory_per_grain 1000000` six steps
  with two rebuilds in 2.08–2.09 against 2.21–2.22 s, the peak unchanged.
- A new row's carried pairs are found by a place that moves forward through its old grain's run
  of the history, back to the run's start only where the old numbering turns back, not by a
  binary search each; the release walks only a row's entries towards higher grains, whose slots
  end the grain's; the run of a row's entries its partners evaluate is counted, not searched for
  (`contact_history_carry`, 10⁵ grains: 21.0–21.6 against 23.2–24.0 ms).

## Choices in the step's passes over the grains

- The kicks and the drift take the grains' arrays through restrict parameters
  (`integrator/velocity_verlet.cpp`), and the step's two checks of every grain (the stability
  guard, the displacement since the last rebuild) count the grains that fail
  (`parallel_count`, `kernel/parallel.hpp`) instead of taking a floating-point maximum. All four
  loops were scalar: through the `Particles` arrays GCC cannot rule out that a force array is a
  velocity array, and it does not vectorise a maximum of doubles without `-ffinite-math-only`.
  `step/hertz_mindlin`, same bits: 0.813–0.848 against 0.869–0.887 ms at 10⁴ grains and
  9.41–10.2 against 10.1–10.9 ms at 10⁵ on one thread, 4.80–5.04 against 5.13–5.47 ms at 10⁵ on
  two.
- The contact loop totals the loads on the walls as it evaluates each grain's wall contacts, each
  block in a row of its own (`WallLoads`, `kernel/wall_loads.hpp`), instead of a pass and a
  parallel loop after it: `step/hertz_mindlin` at 10⁴ grains on two threads 0.456–0.467 against
  0.503–0.514 ms, 1–2 % at 10⁵ grains and on one thread. The loads are summed by contact block
  instead of by blocks of 4096 grains, which moves them in the last bits (at most 2.6·10⁻¹⁴
  relative in a settled 10⁴-grain packing's probes).
- In a deforming cell the kept pairs' share of the affine flow is subtracted from their relative
  velocities in a vector pass of its own (`kernel/contact_batch.cpp`), not in the scalar copy of
  their motion, and the pairs' virial is summed per batch in a local copy, which stays in
  registers, not in the block's in memory, where each pair waited on the stores of the one
  before. A periodic 10⁴-grain packing (`mcdem pack --count 10000 --periodic --pressure 1000
  --youngs-modulus 1e7 --poisson-ratio 0.3`) in the scene of `cases/triaxial/run_case.py` with its
  consolidation cut to 10⁻⁹ s, so the shear stage, and `steps = 2000` (`mcdem run --threads 1`),
  same bits: 2.39–2.42 s, then 2.24–2.28 s with the first, 2.10–2.12 s with both.
"""

NOT_TAKEN = """\
## Approaches measured and not taken

Each was built, timed in alternating runs against the code without it with the benchmark named,
and dropped; none changed a result unless it says so.

- A packed copy of every grain's gathered fields per step: no faster
  (`contact_forces/hertz_mindlin`, 10⁵ grains); the per-batch copy of the kept pairs is faster.
- Software prefetch of the next batch's own grains: no faster (`mcdem run` of the peers' scene);
  the hardware prefetcher already follows them. The partners' prefetch 32 items ahead is kept.
- A second, tighter list inside the Verlet list: it kept 86 % of the items against 76 % within
  reach, so the force loop grew by what the test saved.
- Grains ordered along a Hilbert instead of a Morton curve: the same time (`mcdem run`, peers).
- Sums kept in registers across a grain's items: slower (`step/hertz_mindlin`, 10⁴ grains).
- The multiple-contact items reading copied motion instead of gathering it: slower
  (`contact_forces/multi_contact_lagged`, 10⁴ grains).
- The Boussinesq targets four lanes at a time instead of eight: slower (`multi_contact_cost`).
- Stage one's geometry fused with the set-up of the sums: slower (`multi_contact_stage/lagged`).
- The Boussinesq kernels kept across the iterated sweeps: slower (`multi_contact_cost`): storing
  and reloading a lane costs more than computing it.
- A law-of-cosines form of the Boussinesq term: about a quarter fewer flops in the term, but close
  contact points lose precision and results change; considered, not built.
- The contact blocks handed to the threads dynamically: no faster on two threads.
- A grain's contact block found by libdivide's multiply and shift instead of a 32-bit division
  once a row: no faster (`contact_history_carry`, 10⁵ grains).
- Waiting threads spinning 1000 turns before they sleep (`GOMP_SPINCOUNT=1000`) instead of
  sleeping at once: at 10⁴ grains the sleeping threads' wake-ups bound a two-thread step (its
  integration stage is no faster on two threads than on one), and alone the spin made a
  settled 10⁴-grain packing's 2000 steps 0.928 against 1.094 s; but beside a two-thread job they
  took 2.408 against 1.900 s, 0.385 of the run alone against 0.576 (`bench/fair_share.py`,
  fastest of three).
- The neighbour rows' chunks of cells handed to the threads as they finish, for a packing that
  fills its grid unevenly: no faster (the drifting run's neighbour stage on two threads,
  1.19–1.29 against 1.24–1.31 s).
- The kept candidates of a stencil compressed sixteen at a time in an AVX-512 register: no faster
  than the scalar compaction (`neighbor_list_build`, 28.3–29.1 against 28.4–29.3 ms).
- Two sources a pass in the Boussinesq sums, their chains through the square root and the
  division interleaved (each target still takes its sources in order): slower
  (`multi_contact_stage/lagged`, 1.54–1.55 against 1.48–1.49 ms at 10⁴ grains).
- The multiple-contact items' pass that sets δ_eff kept scalar instead of GCC's vector gathers:
  the same (`multi_contact_cost 100000`, lagged, 35.1–35.3 against 35.3–35.6 ms a step); so was
  stage one's row geometry kept scalar.
- The twin entry's induced sum written beside each entry by the sums stage, so that the
  multiple-contact items read it in order instead of through the mirror index: slower
  (`step/multi_contact_lagged`, 10⁵ grains, 36.8–39.3 against 34.9–35.6 ms): the scattered
  stores stall the sums stage more than the gathers cost the items. Prefetching the twins' sums
  for a whole batch, or the next grain's partners in the sums stage, was no faster.
- In a periodic cell, each list entry's image found at the rebuild (a one-byte code) and every
  item shifted by it, without rounding and without splitting a batch into runs: slower than
  rounding the items of the grains that reach through a face (`step/hertz_mindlin_periodic`,
  10⁵ grains, 11.1 against 10.7 ms in alternating rounds), same bits.
- The geometric terms of each grain's mixed-precision sums kept between steps, over its
  candidates, and reused while every candidate's contact point and normal stay within a
  tolerance of where the terms were made (this changes results, by about the tolerance: at 10⁻³
  of the radius the hydrogel case's peak plate force moves by 6·10⁻⁵ from double, at 10⁻⁴ by
  7·10⁻⁶). Faster on the hydrogel case, whose 514 grains' terms stay in the caches: 1.98 s
  against 2.16–2.24 s for the mixed sums over its first 0.15 s (`mcdem run`, one thread, 10⁻³),
  1.90 times the classical run against 2.09 for the mixed sums in the same round. Slower on
  dense packings (`multi_contact_cost`, 10⁵ grains: 4.55 against 3.76 times the classical
  step), where the terms and the reference positions (about 1 KB a grain, counted from the
  arrays' sizes) come from memory; the same time in the stage alone at 10⁴ grains
  (`multi_contact_stage/lagged_mixed`).
- The first half kick, the drift and the step's checks of the new positions (the stability
  guard, the displacement since the last rebuild) in one pass instead of four: the same time on
  one and two threads (`mcdem run` of a 10⁵-grain packing, 300 steps: 3.00–3.01 against
  3.01–3.12 s, and 1.65–1.68 against 1.68–1.70 s). At 10⁴ grains on two threads, where each
  loop's wake-up of the sleeping threads counts, the kick and the drift alone in one pass:
  1.05–1.08 against 1.08–1.10 s for 2000 steps of a settled packing, 2–3 %; with the two checks
  in one pass as well, 1.04–1.05 against 1.08–1.10 s, 4 %, and the same at 10⁵ grains. Measured
  again once the loops were vectorised, the kick and the drift in one pass: 1–2 %
  (`step/hertz_mindlin` at 10⁴ grains, 0.807–0.825 against 0.822–0.839 ms on one thread,
  0.421–0.464 against 0.424–0.469 ms on two; the same at 10⁵).
- The contact loop's partner sums made without a branch, a pair whose partner leaves the block
  adding to a spare slot: slower (`step/hertz_mindlin`, 0.823–0.845 against 0.818–0.829 ms at
  10⁴ grains, 9.47–9.66 against 9.37–9.93 ms at 10⁵).
- A batch's partners summed first and then each row in registers (a new row loading its grain's
  sums, an item of the same row a spare, so that no load waits on the last item's stores; the
  same bits): faster at 10⁴ grains (0.799–0.815 against 0.821–0.835 ms), slower at 10⁵
  (9.96–10.1 against 9.31–9.47 ms on one thread, 5.05–5.08 against 4.75–4.89 on two).
- The mappings a rebuild frees kept for its later maps of about the same length, instead of being
  unmapped: 51 against 61 ms a build of the drifting run, but the old springs then stay resident
  through the list build, and the peak at 10⁶ grains rose from 430 to 712 bytes a grain.
- The reach test and the copy of the kept pairs' motion in one pass: slower
  (`contact_forces/hertz_mindlin`, 0.78–0.80 against 0.755–0.757 ms at 10⁴ grains, 9.09–9.55
  against 8.73–8.77 ms at 10⁵): every item then copies the motion, kept or not.
- The multiple-contact stage's normal and δ_L copied in order by the touching compaction, so that
  the law's loop does not gather them: within the noise (`contact_forces/multi_contact_lagged`,
  2.64–2.66 against 2.68–2.71 ms at 10⁴ grains, 32.4–32.5 against 32.9–33.9 ms at 10⁵).
- The rebuild's slot loops split into the row's two runs of evaluated entries instead of testing
  each entry: slower (`contact_history_carry`, 22.2–22.6 against 21.0–21.2 ms at 10⁵ grains).
"""


def run(command, cwd=ROOT, env=None):
    """Runs a command, returns its stdout; stops the report when it fails."""
    global load_before
    load_before = os.getloadavg()[0]
    shown = " ".join(str(c) for c in command)
    print(f"report: {shown}", flush=True)
    done = subprocess.run([str(c) for c in command], cwd=cwd, env=env, capture_output=True,
                          text=True)
    if done.returncode != 0:
        sys.exit(f"report: `{shown}` failed ({done.returncode}):\n{done.stdout}\n{done.stderr}")
    return done.stdout


# The load average before the last command run: on a shared machine, what the other jobs took.
load_before = 0.0


def per_grain(nanoseconds):
    return f"{nanoseconds / 1e3:.3g} µs" if nanoseconds >= 1e3 else f"{nanoseconds:.3g} ns"


def commit():
    described = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT,
                               capture_output=True, text=True).stdout.strip() or "unknown"
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
                           capture_output=True, text=True).stdout.strip()
    return described + (" with uncommitted changes" if dirty else "")


def machine():
    model, cores = "unknown CPU", os.cpu_count()
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
        flags = next((line for line in open("/proc/cpuinfo") if line.startswith("flags")), "")
        if "avx512f" in flags.split():
            model += ", AVX-512"
    except OSError:
        pass
    memory = ""
    try:
        kib = int(next(line for line in open("/proc/meminfo") if line.startswith("MemTotal"))
                  .split()[1])
        memory = f", {kib / 2**20:.0f} GiB"
    except (OSError, StopIteration):
        pass
    return f"{cores} cores of an {model}{memory}"


def case_copy(scene, folder, name, steps=None, precision=None):
    """A copy of a case scene, its data path made absolute; cut to `steps` steps, or with the
    induced sums in `precision`, when given."""
    text = scene.read_text()
    text = text.replace('file = "data/', f'file = "{CASE / "data"}/')
    if steps is not None:
        text, count = re.subn(r"^duration = .*$", f"steps = {steps}", text, flags=re.M)
        if count != 1:
            sys.exit(f"report: cannot cut {scene} to {steps} steps")
    if precision is not None:
        text, count = re.subn(r"^(coupling = .*)$", rf'\1\nprecision = "{precision}"', text,
                              flags=re.M)
        if count != 1:
            sys.exit(f"report: no coupling line in {scene} to add the precision to")
    copy = Path(folder) / name
    copy.write_text(text)
    return copy


def plate_force_peak(probes):
    lines = probes.read_text().splitlines()
    column = lines[0].split(",").index("wall.top.fz")
    return max(float(line.split(",")[column]) for line in lines[1:])


def hydrogel(mcdem, quick, folder, headline):
    rows = []
    for name, label, precision in (
            ("classical.toml", "classical Hertz–Mindlin", None),
            ("multicontact.toml", "multiple-contact, γ = 1.125, lagged", None),
            ("multicontact.toml", "the same, mixed-precision sums", "mixed")):
        copy = name.replace(".toml", f"-{precision}.toml" if precision else ".toml")
        scene = (case_copy(CASE / name, folder, copy, 2000 if quick else None, precision)
                 if quick or precision else CASE / name)
        out = Path(folder) / copy.replace(".toml", "")
        start = time.monotonic()
        summary = run([mcdem, "run", scene, "--threads", "1", "--out", out])
        seconds = time.monotonic() - start
        steps = int(re.search(r"mcdem: (\d+) steps", summary).group(1))
        rows.append((label, steps, seconds, plate_force_peak(out / "probes.csv")))
    command = ("`build/mcdem run cases/hydrogel-compression/classical.toml --threads 1`, then "
               "`multicontact.toml`, then `multicontact.toml` with `precision = \"mixed\"`" +
               (" (quick: cut to 2000 steps)" if quick else ""))
    text = ["## The hydrogel reference case", "",
            f"{command}; wall time of the whole command, one run each. 514 grains, the plate "
            "down 30.1 mm and back up twice (docs/model.md §5).", "",
            "| run | steps | wall time [s] | steps/s | peak plate force [N] | time ratio |",
            "|---|---|---|---|---|---|"]
    (_, _, classical_seconds, classical_peak), (_, _, model_seconds, model_peak) = rows[:2]
    mixed_seconds, mixed_peak = rows[2][2], rows[2][3]
    headline["hydrogel_forces"] = (f"peak plate force {classical_peak:.3f} N classical, "
                                   f"{model_peak:.3f} N multiple-contact: "
                                   f"**{model_peak / classical_peak:.2f} times**")
    headline["hydrogel_times"] = (f"{classical_seconds:.1f} s classical, {model_seconds:.1f} s "
                                  f"multiple-contact: {model_seconds / classical_seconds:.2f} "
                                  f"times; with mixed-precision sums {mixed_seconds:.1f} s, "
                                  f"{mixed_seconds / classical_seconds:.2f} times, peak force "
                                  f"within {abs(mixed_peak / model_peak - 1):.1g} of double")
    for label, steps, seconds, peak in rows:
        text.append(f"| {label} | {steps} | {seconds:.1f} | {steps / seconds:.0f} | {peak:.3f} | "
                    f"{seconds / rows[0][2]:.2f} |")
    return text + [""]


def google_benchmark(binary, pattern, quick, repetitions=3, env=None):
    """Median real time [ms] and counters of each benchmark matching `pattern`."""
    arguments = [binary, f"--benchmark_filter={pattern}", "--benchmark_format=json"]
    if quick:
        arguments += ["--benchmark_min_time=0.01"]
    else:
        arguments += [f"--benchmark_repetitions={repetitions}",
                      "--benchmark_report_aggregates_only=true"]
    results = {}
    for b in json.loads(run(arguments, env=env))["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        name = b.get("run_name", b["name"]).replace("/real_time", "")
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
        results[name] = dict(b, ms=b["real_time"] * scale)
    return results


def stage_tables(stages, quick, headline):
    sizes = ["10000"] if quick else ["10000", "100000"]
    grains = "|".join(sizes)
    filter_classical = (f"(cell_grid_build|neighbor_list_build|space_filling_reorder|"
                        f"contact_history_carry|"
                        f"contact_forces/hertz_mindlin|integration|step/hertz_mindlin|"
                        f"multi_contact_stage/lagged)/"
                        f"grains:({grains})/threads:1")
    r = google_benchmark(stages, filter_classical, quick)
    repetition = "one short repetition" if quick else "medians of three repetitions"
    heads = " | ".join(f"{int(s):,} grains [ms]".replace(",", " ") for s in sizes)
    text = ["## The classical Hertz–Mindlin step, by stage", "",
            f"`build/bench/mcdem_stages --benchmark_filter='{filter_classical}'` "
            f"(one thread, {repetition}; a settled packing from `mcdem pack`, radii uniform in "
            "[0.8, 1.2] r̄, damping and friction; milliseconds per call).", "",
            f"| stage | {heads} | per grain at {int(sizes[-1]):,} |".replace(",", " "),
            "|---|" + "---|" * len(sizes) + "---|"]
    stages_shown = [("neighbour update: cell grid", "cell_grid_build"),
                    ("neighbour update: Verlet rows", "neighbor_list_build"),
                    ("neighbour update: space-filling reorder", "space_filling_reorder"),
                    ("neighbour update: contact history carried", "contact_history_carry"),
                    ("contact forces", "contact_forces/hertz_mindlin"),
                    ("integration (two half kicks and a drift)", "integration"),
                    ("**whole step**", "step/hertz_mindlin")]
    for label, key in stages_shown:
        cells = [f"{r[f'{key}/grains:{s}/threads:1']['ms']:.3g}" for s in sizes]
        last = r[f"{key}/grains:{sizes[-1]}/threads:1"]["ms"] * 1e6 / int(sizes[-1])
        text.append(f"| {label} | " + " | ".join(cells) + f" | {per_grain(last)} |")
    steps = [r[f"step/hertz_mindlin/grains:{s}/threads:1"] for s in sizes]
    largest = sizes[-1]
    headline["stages"] = {key: r[f"{key}/grains:{largest}/threads:1"] for _, key in stages_shown}
    headline["stages"]["multi_contact_stage/lagged"] = \
        r[f"multi_contact_stage/lagged/grains:{largest}/threads:1"]
    headline["stage_grains"] = int(largest)
    rate = int(sizes[-1]) / (steps[-1]["ms"] * 1e-3)
    headline["step"] = (f"{rate / 1e6:.1f} M particle-steps/s ({steps[-1]['ms']:.3g} ms per step "
                        f"of {int(sizes[-1]):,} grains".replace(",", " ") +
                        f", {steps[-1]['bytes_per_grain']:.0f} bytes per grain)")
    text.append("| particle-steps per second | " +
                " | ".join(f"{int(s) / (b['ms'] * 1e-3) / 1e6:.1f} M" for s, b in zip(sizes, steps))
                + " | |")
    text.append("| memory per grain / per contact | " +
                " | ".join(f"{b['bytes_per_grain']:.0f} B / {b['bytes_per_contact']:.0f} B"
                           for b in steps) + " | |")
    text += ["", "A step rebuilds the neighbour list only when a grain has moved half the skin: "
             "the settled packing rebuilds rarely, so the whole step is mostly the contact forces "
             "and the integration.", ""]

    # Two threads: the same benchmark at 1 and 2 threads, interleaved so drift hits both alike.
    size = sizes[-1]
    filter_threads = f"step/hertz_mindlin/grains:({'|'.join(sizes)})/"
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    arguments_note = "" if quick else " --benchmark_enable_random_interleaving=true"
    threads = google_benchmark(stages, filter_threads, quick, repetitions=6, env=env) if quick \
        else google_benchmark_interleaved(stages, filter_threads, env)
    load = load_before
    def thread_times(grains):
        return (threads[f"step/hertz_mindlin/grains:{grains}/threads:1"]["ms"],
                threads[f"step/hertz_mindlin/grains:{grains}/threads:2"]["ms"])
    one, two = thread_times(size)
    interleaved = "medians of six, the thread counts interleaved"
    headline["threads"] = "speed-up " + ", ".join(
        f"{t[0] / t[1]:.2f} at {int(grains):,} grains".replace(",", " ")
        for grains in reversed(sizes) for t in [thread_times(grains)])
    text += ["## Two threads", "",
             f"`OMP_WAIT_POLICY=passive build/bench/mcdem_stages "
             f"--benchmark_filter='{filter_threads}'{arguments_note}` "
             f"({'one short repetition' if quick else interleaved}; load average "
             f"{load:.2f} before it, this script's own runs included: two threads need "
             "the second core free of other jobs).",
             "", "| grains | 1 thread [ms] | 2 threads [ms] | speed-up |", "|---|---|---|---|",
             *[f"| {int(grains):,} | {t[0]:.3g} | {t[1]:.3g} | {t[0] / t[1]:.2f} |"
               .replace(",", " ") for grains in sizes for t in [thread_times(grains)]], "",
             "More threads, the time of `mcdem run` by stage, runs beside other jobs and the "
             "thread binding: [scaling.md](scaling.md) (`bench/scaling.py`, "
             "`bench/fair_share.py`).", ""]

    # What each effect costs: the contact evaluation on the same fixed state.
    filter_effects = f"contact_forces/.*/grains:({grains})/threads:1"
    e = google_benchmark(stages, filter_effects, quick)
    text += ["## What each effect costs", "",
             f"`build/bench/mcdem_stages --benchmark_filter='{filter_effects}'` "
             f"({repetition}): the contact evaluation alone on the same fixed state, each row "
             "adding one effect to the row above; memory is the whole run's per grain. An effect "
             "that is off is compiled out and allocates nothing.", "",
             f"| effects | {heads} | bytes per grain |", "|---|" + "---|" * len(sizes) + "---|"]
    for label, key in (("Hertz, frictionless, undamped", "hertz"),
                       ("+ viscous damping", "hertz_damping"),
                       ("+ Mindlin friction (springs)", "hertz_mindlin"),
                       ("+ rolling resistance", "hertz_mindlin_rolling"),
                       ("+ multiple-contact model, lagged", "multi_contact_lagged")):
        rows = [e[f"contact_forces/{key}/grains:{s}/threads:1"] for s in sizes]
        text.append(f"| {label} | " + " | ".join(f"{b['ms']:.3g}" for b in rows) +
                    f" | {rows[-1]['bytes_per_grain']:.0f} |")
    return text + [""]


def periodic_cost(stages, quick):
    """The step in a periodic cell against the walled packing of the same recipe, per grain and
    per neighbour-list entry: the walled packing's surface grains have fewer partners."""
    size = "10000" if quick else "100000"
    pattern = f"step/hertz_mindlin(_periodic)?/grains:{size}/threads:1"
    r = google_benchmark(stages, pattern, quick) if quick else fastest_interleaved(stages, pattern)
    walled = r[f"step/hertz_mindlin/grains:{size}/threads:1"]
    periodic = r[f"step/hertz_mindlin_periodic/grains:{size}/threads:1"]
    text = ["## A periodic cell", "",
            f"`build/bench/mcdem_stages --benchmark_filter='{pattern}'"
            f"{'' if quick else ' --benchmark_enable_random_interleaving=true'}` "
            f"({'one short repetition' if quick else 'fastest of five repetitions of 2 s, interleaved'}): the same "
            "recipe packed by `mcdem pack` between walls and by `mcdem pack --periodic`. A grain "
            "near a face takes the nearest image of its partners through it; the walled packing's "
            "grains near its walls have fewer partners, so the fair comparison is per list entry, "
            "which the compaction and the law scale with.", "",
            "| packing | ms per step | list entries per grain | contacts per grain | "
            "ns per list entry |", "|---|---|---|---|---|"]
    for label, b in (("walls", walled), ("periodic", periodic)):
        per_entry = b["ms"] * 1e6 / (b["list_entries_per_grain"] * int(size))
        text.append(f"| {label} | {b['ms']:.3g} | {b['list_entries_per_grain']:.3f} | "
                    f"{b['contacts_per_grain']:.3f} | {per_entry:.3g} |")
    per_step = periodic["ms"] / walled["ms"]
    per_entry = per_step * walled["list_entries_per_grain"] / periodic["list_entries_per_grain"]
    text += ["", f"Periodic over walled: {100 * (per_step - 1):+.1f} % per step, "
             f"{100 * (per_entry - 1):+.1f} % per list entry (wall contacts count in the walled "
             "packing's contacts).", ""]
    return text


def fastest_interleaved(binary, pattern):
    """The fastest of five interleaved repetitions of 2 s of each benchmark: a difference of a few
    percent between two benchmarks, which the medians of short runs on a shared machine blur."""
    arguments = [binary, f"--benchmark_filter={pattern}", "--benchmark_format=json",
                 "--benchmark_repetitions=5", "--benchmark_enable_random_interleaving=true",
                 "--benchmark_min_time=2"]
    results = {}
    for b in json.loads(run(arguments))["benchmarks"]:
        if b.get("run_type") == "aggregate":
            continue
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
        name = b.get("run_name", b["name"]).replace("/real_time", "")
        if name not in results or b["real_time"] * scale < results[name]["ms"]:
            results[name] = dict(b, ms=b["real_time"] * scale)
    return results


def google_benchmark_interleaved(binary, pattern, env):
    arguments = [binary, f"--benchmark_filter={pattern}", "--benchmark_format=json",
                 "--benchmark_repetitions=6", "--benchmark_report_aggregates_only=true",
                 "--benchmark_enable_random_interleaving=true", "--benchmark_min_time=0.3"]
    results = {}
    for b in json.loads(run(arguments, env=env))["benchmarks"]:
        if b.get("aggregate_name") == "median":
            scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
            results[b["run_name"].replace("/real_time", "")] = dict(b, ms=b["real_time"] * scale)
    return results


def multi_contact_cost(binary, quick, headline):
    runs = [("10000", "10", "1")] if quick else [("10000", "40", "5"), ("100000", "10", "5")]
    tables = []
    for grains, steps, repeats in runs:
        output = run([binary, grains, steps, repeats, "1"])
        rows = [line for line in output.splitlines() if line.startswith("| ") and
                not line.startswith("| mode")]
        tables.append((grains, output.splitlines()[0], rows))
        for row in rows:
            cells = [c.strip() for c in row.strip("|").split("|")]
            headline.setdefault("ratios", {}).setdefault(cells[0], []).append(
                (grains, float(cells[-1])))
    commands = " and ".join(f"`build/bench/multi_contact_cost {g} {s} {r} 1`" for g, s, r in runs)
    text = ["## The multiple-contact model against the classical step", "",
            f"{commands} (grains, steps per repeat, repeats, threads): the modes interleaved in "
            "one process on the same settled packing, medians.", ""]
    for grains, heading, rows in tables:
        text += [f"{heading}:", "",
                 "| mode | ms per step | particle-steps/s | sweeps per step | ratio to classical |",
                 "|---|---|---|---|---|"] + rows + [""]
    return text


# The least each stage must move between the core and memory and compute, per grain, counted
# from the code: every array it reads or writes once (8 bytes a double, 4 an index), the
# arithmetic it cannot skip, and its square roots and divisions, which have units of their own.
# E is the list entries, C the stencil candidates and Z the contacts per grain (the benchmarks'
# counters); a pair is evaluated once, E/2 items a grain. The Hertz–Mindlin force of a touching
# pair is about 100 flops (the separation's norm, the Hertz stiffness, damping, the spring's
# update and Coulomb's cap, the torques). L is the lanes the multiple-contact sums compute a
# grain (multi_contact_stage's lanes_per_grain: each source against a whole chunk of targets),
# each 45 flops, a square root and a division (add_source_terms in kernel/multi_contact.cpp).
def stage_needs(entries, candidates, contacts, lanes):
    items = entries / 2
    return [
        ("cell grid", "cell_grid_build", 3 * 8 + 2 * 4, 0, (0, 0),
         "centres read; a cell and a place in the sorted order written"),
        ("Verlet rows", "neighbor_list_build", 2 * 4 * 8 + 4 * entries + 2 * 4, 9 * candidates,
         (0, 0), "grid-order copies of centres and radii written and read, the rows written; "
         "9 flops a candidate"),
        ("space-filling reorder", "space_filling_reorder", 2 * 152 + 4, 0, (0, 0),
         "every per-grain array (152 bytes) read and written"),
        ("contact history carried", "contact_history_carry", 36 * entries + 28 * contacts + 12,
         0, (0, 0), "old and new rows read, the springs of each row's upper entries read, each "
         "carried pair (its upper grain and spring) written and read, the new springs and items "
         "written"),
        ("contact forces", "contact_forces/hertz_mindlin",
         11 * 8 + 6 * 8 + items * (8 + 2 * 24), 8 * items + 100 * contacts / 2,
         (contacts / 2, contacts / 2),
         "centres, radii, motion read, forces and torques written; each item's indices read, "
         "its spring read and written; 8 flops a reach test"),
        ("integration", "integration", 2 * (14 * 8 + 6 * 8) + 9 * 8, 2 * 12 + 6, (0, 0),
         "two half kicks (forces, torques, motion, inverse mass and inertia read, motion "
         "written) and a drift"),
        ("multiple-contact sums (lagged)", "multi_contact_stage/lagged",
         4 * 8 + entries * (4 + 24 + 4 * 8), 30 * entries + 45 * lanes,
         (entries + lanes, entries + lanes),
         f"{lanes:.0f} lanes a grain; each entry's partner read, its normal, overlap and sum "
         "written, its force and effective overlap read; 30 flops an entry for its geometry "
         "and set-up"),
    ]


def stage_bounds(headline, bandwidth, flops, roots, divisions):
    stages, grains = headline["stages"], headline["stage_grains"]
    entries = stages["neighbor_list_build"]["entries_per_grain"]
    candidates = stages["cell_grid_build"]["candidates_per_grain"]
    contacts = stages["contact_forces/hertz_mindlin"]["contacts_per_grain"]
    lanes = stages["multi_contact_stage/lagged"]["lanes_per_grain"]
    terms = stages["multi_contact_stage/lagged"]["terms_per_grain"]
    text = ["## Where each stage stands against its bound", "",
            f"The same {grains:,} grains' stages (the tables above, ns a grain) against the least "
            "time their memory traffic and arithmetic take at the rates above, counted from the "
            f"code (`stage_needs` in bench/report.py) with {entries:.2f} list entries, "
            f"{candidates:.1f} stencil candidates and {contacts:.2f} contacts a grain. A stage "
            "whose arrays stay in the caches can beat the memory bound. The arithmetic bound is "
            "the larger of the flops' time and that of the square roots and divisions, which "
            "run on units of their own.".replace(",", " ", 1), "",
            "| stage | measured [ns] | bytes | flops | memory bound [ns] | arithmetic bound [ns] "
            "| measured / bound | counted |", "|---|---|---|---|---|---|---|---|"]
    for label, key, bytes_moved, work, (sqrts, divides), what in \
            stage_needs(entries, candidates, contacts, lanes):
        measured = stages[key]["ms"] * 1e6 / grains
        memory = 1e9 * bytes_moved / bandwidth
        arithmetic = 1e9 * max(work / flops, sqrts / roots + divides / divisions)
        text.append(f"| {label} | {measured:.3g} | {bytes_moved:.0f} | {work:.0f} | "
                    f"{memory:.2g} | {arithmetic:.2g} | {measured / max(memory, arithmetic):.2g} "
                    f"| {what} |")
    return text + ["", "Far above both bounds the stages wait on what the counts leave out: the "
                   "latency of loads that depend on an index (a partner's values, a candidate's "
                   "cell), short loops of a few items, and the scalar passes that keep the "
                   "vector loops free of gathers. The multiple-contact sums compute "
                   f"{lanes:.0f} lanes a grain for {terms:.0f} terms that count "
                   f"({terms / lanes:.0%}): a source's chunk of eight targets runs whole over a "
                   "row of fewer.", ""]


def machine_bounds(binary, quick, headline):
    r = google_benchmark(binary, ".", quick)
    triad = r["memory_triad"]
    multiply_adds = r["multiply_add"]["items_per_second"]
    text = ["## The machine's bounds", "",
            "`build/bench/machine_bounds` (one core): streaming bandwidth (a triad on arrays far "
            "larger than the caches) and the throughput of vectorised double operations on data "
            "in L1, without fused multiply-add (the engine is built with `-ffp-contract=off`).", "",
            "| measure | rate |", "|---|---|",
            f"| streaming from memory | {triad['bytes_per_second'] / 1e9:.1f} GB/s |",
            f"| multiply-adds (2 flops each) | {2 * multiply_adds / 1e9:.1f} Gflop/s |",
            f"| square roots | {r['square_root']['items_per_second'] / 1e9:.1f} G/s |",
            f"| divisions | {r['division']['items_per_second'] / 1e9:.1f} G/s |", ""]
    return text + stage_bounds(headline, triad["bytes_per_second"], 2 * multiply_adds,
                               r["square_root"]["items_per_second"],
                               r["division"]["items_per_second"])


def peers(build, quick, asked):
    text = ["## Against LAMMPS and LIGGGHTS", ""]
    if asked and shutil.which("lmp"):
        arguments = [ROOT / "bench" / "peers" / "run_peers.py", "--mcdem", build / "mcdem"]
        arguments += ["--quick"] if quick else ["--repeats", "3"]
        output = run(arguments)
        text += [f"`bench/peers/run_peers.py {'--quick' if quick else '--repeats 3'}` "
                 "(bench/peers/README.md):", "", "```"] + output.strip().splitlines() + ["```", ""]
        output = run(arguments + ["--drift", "20"])
        text += ["### The neighbour stage on a run that rebuilds", "",
                 f"`bench/peers/run_peers.py {'--quick' if quick else '--repeats 3'} --drift 20`:",
                 "", "```"] + output.strip().splitlines() + ["```", ""]
    else:
        text += [PEERS_LAST_RUN, PEERS_DRIFT_LAST_RUN]
    return text


def grain_step_by_size(build, quick, asked):
    text = ["## The grain-step against the packing's size", ""]
    if asked:
        arguments = [ROOT / "bench" / "grain_step_by_size.py", "--mcdem", build / "mcdem"]
        arguments += ["--sizes", "10000,100000", "--repeats", "1"] if quick else []
        output = run(arguments)
        table = output[output.index("`mcdem run"):]
        text += [f"`bench/grain_step_by_size.py{' --sizes 10000,100000 --repeats 1' if quick else ''}`"
                 ": settled packings from `mcdem pack --seed 1`, at rest, the scene `mcdem pack` "
                 "writes, " + table.strip(), ""]
    else:
        text += [SIZES_LAST_RUN]
    return text


def summary(headline):
    """The headline numbers of the tables below, for the README."""
    def ratios(mode):
        return ", ".join(f"{r:.2f} at {int(g):,} grains".replace(",", " ")
                         for g, r in headline["ratios"][mode])
    return ["## Summary", "",
            "| measure | result |", "|---|---|",
            f"| hydrogel case, one thread | {headline['hydrogel_forces']}; run time "
            f"{headline['hydrogel_times']} |",
            f"| classical Hertz–Mindlin step, one thread | {headline['step']} |",
            f"| two threads | {headline['threads']} |",
            "| multiple-contact step over the classical step | "
            f"lagged {ratios('multi-contact, lagged')}; "
            f"iterated to 1e-4 {ratios('multi-contact, iterated 1e-4')}; "
            f"lagged with mixed-precision sums {ratios('multi-contact, lagged, mixed')} |",
            "| against LAMMPS, 10⁵ grains | mcdem 2.20 times as fast on one core, 2.15 on two "
            "(commit 1acd24b, below) |",
            ""]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="short runs, to check the script")
    parser.add_argument("--build", default=str(ROOT / "build"))
    parser.add_argument("--out", help="default: docs/performance.md (out/performance-quick.md "
                                      "with --quick)")
    parser.add_argument("--peers", action="store_true",
                        help="also run bench/peers/run_peers.py (needs LAMMPS)")
    parser.add_argument("--sizes", action="store_true",
                        help="also run bench/grain_step_by_size.py (packs 10^6 grains)")
    args = parser.parse_args()
    build = Path(args.build).resolve()
    out = Path(args.out) if args.out else (
        ROOT / "out" / "performance-quick.md" if args.quick else ROOT / "docs" / "performance.md")
    for binary in ("mcdem", "bench/mcdem_stages", "bench/multi_contact_cost",
                   "bench/machine_bounds"):
        if not (build / binary).exists():
            sys.exit(f"report: no {build / binary} (build the release preset first: tools/setup)")

    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    head = ["# Performance", "",
            "<!-- Generated by bench/report.py; edit the script, not this file. -->", "",
            f"Measured at commit {commit()} on {date}, on {machine()}, with the release build "
            "(`-march=native`) of `tools/setup`, one thread unless a table says otherwise. "
            "Regenerate with `bench/report.py` (about five minutes; `--quick` checks the script in "
            "a quarter of a minute). Timings on a machine shared with other jobs vary by tens of "
            "percent between runs: compare numbers from one run of the script.", ""]
    if args.quick:
        head += ["**Quick mode: short runs, not for quoting.**", ""]
    with tempfile.TemporaryDirectory(prefix="mcdem-report-") as folder:
        headline = {}
        body = hydrogel(build / "mcdem", args.quick, folder, headline)
        body += stage_tables(build / "bench" / "mcdem_stages", args.quick, headline)
        body += periodic_cost(build / "bench" / "mcdem_stages", args.quick)
        body += multi_contact_cost(build / "bench" / "multi_contact_cost", args.quick, headline)
        body += machine_bounds(build / "bench" / "machine_bounds", args.quick, headline)
        body += grain_step_by_size(build, args.quick, args.sizes)
        body += peers(build, args.quick, args.peers)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(head + summary(headline) + body) + "\n" + CHOICES + "\n" + NOT_TAKEN)
    print(f"report: wrote {out}")


if __name__ == "__main__":
    main()
