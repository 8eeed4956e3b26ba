#!/usr/bin/python3
"""The cost of a grain-step against the packing's size: settled packings from `mcdem pack` run at
rest, one thread, by `mcdem run`.

For each size the script packs once (seed 1, kept in the work folder), runs the scene `mcdem pack`
writes beside its file for enough steps that every size does about the same work, three times,
and prints the fastest run's particle-steps per second with the time a grain-step spends in the
contact forces and in the integration (`summary.toml`'s stages). A packing at rest rebuilds its
list rarely, so the table is of the step itself; the rebuilds column says how many there were.

    bench/grain_step_by_size.py                      # 10^4, 10^5 and 10^6 grains: about 4 minutes
    bench/grain_step_by_size.py --sizes 10000,100000 --repeats 5
"""
import argparse
import sys
import tomllib
from pathlib import Path

# The packings and scenes are made as the scaling study makes them (bench/scaling.py).
from scaling import model_scene, packing, run

ROOT = Path(__file__).resolve().parent.parent

# Steps per size: about 4·10⁷ grain-steps a run, and no fewer than 100 steps.
GRAIN_STEPS = 40_000_000
FEWEST_STEPS = 100


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", default="10000,100000,1000000")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--mcdem", default=str(ROOT / "build" / "mcdem"))
    parser.add_argument("--work", default=str(ROOT / "out" / "grain-step-by-size"))
    args = parser.parse_args()
    mcdem = Path(args.mcdem).resolve()
    if not mcdem.exists():
        sys.exit(f"grain_step_by_size: no mcdem at {mcdem} (build it, or give --mcdem)")
    work = Path(args.work).resolve()
    work.mkdir(parents=True, exist_ok=True)

    rows = []
    for grains in (int(s) for s in args.sizes.split(",")):
        steps = max(FEWEST_STEPS, GRAIN_STEPS // grains)
        scene = model_scene(packing(mcdem, grains, work, None), "classical", steps)
        fastest = None
        for _ in range(args.repeats):
            out = work / f"out-{grains}"
            run([mcdem, "run", scene, "--threads", 1, "--overwrite", "--out", out])
            summary = tomllib.loads((out / "summary.toml").read_text())
            if fastest is None or summary["run"]["seconds"] < fastest["run"]["seconds"]:
                fastest = summary
        seconds = fastest["run"]["seconds"]
        per = 1e9 / (grains * steps)
        rows.append((grains, steps, grains * steps / seconds,
                     fastest["stages"]["contact_forces"]["seconds"] * per,
                     fastest["stages"]["integration"]["seconds"] * per,
                     fastest["run"]["rebuilds"]))
        print(f"  {grains} grains: {seconds:.2f} s", flush=True)

    print(f"\n`mcdem run --threads 1`, fastest of {args.repeats}:\n")
    print("| grains | steps | particle-steps/s | contact forces [ns a grain-step] | "
          "integration [ns a grain-step] | rebuilds |")
    print("|---|---|---|---|---|---|")
    for grains, steps, rate, forces, integration, rebuilds in rows:
        print(f"| {grains} | {steps} | {rate / 1e6:.2f} M | {forces:.1f} | {integration:.1f} | "
              f"{rebuilds} |")
    rates = [r[2] for r in rows]
    print(f"\nfastest over slowest: {max(rates) / min(rates):.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
