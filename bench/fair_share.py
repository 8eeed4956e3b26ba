#!/usr/bin/python3
"""How a run fares when another mcdem job shares its cores.

    bench/fair_share.py SCENE [--mcdem build/mcdem] [--steps 300] [--rounds 3] [--threads 2]
                              [--jobs 1] [--env KEY=VALUE ...]

Runs SCENE for --steps steps with --threads threads and with one thread, alone, and then again
while --jobs other --threads-thread `mcdem run`s of the same scene run beside it (started first
and kept running until the last measured run ends); each alternating, fastest of --rounds. More
jobs load the machine further, where waiting threads that spin do the most harm. Each time is
the time of the steps from the run's summary.toml. Prints a table of the times and throughputs
and the two figures of merit: the loaded --threads run against its solo throughput (its fair
share of the cores is 1/(jobs + 1) when the other jobs use them as well as it does) and against
one thread under the same load (it should never be slower). --env sets a variable for every run,
the load jobs' too, to compare wait policies, e.g. --env OMP_WAIT_POLICY=active.

SCENE is typically one of `mcdem pack`, e.g. `mcdem pack --count 100000 --seed 1 -o p.data`
writes p.toml. Say the machine's load (`uptime`) with the numbers: other jobs change them.
"""
import argparse
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def scene_with_steps(scene: Path, steps: int, folder: Path) -> Path:
    """A copy of the scene beside it (its particle file is relative to it) with `steps` steps."""
    text = scene.read_text()
    time_table = re.search(r"^\[time\]\s*$", text, re.M)
    if not time_table:
        sys.exit(f"{scene}: has no [time] table")
    head, tail = text[: time_table.end()], text[time_table.end():]
    tail = re.sub(r"^\s*(steps|duration)\s*=.*$", "", tail, flags=re.M)
    copy = scene.parent / f".{scene.stem}-{folder.name}-{steps}.toml"
    copy.write_text(f"{head}\nsteps = {steps}\n{tail}")
    return copy


def start(mcdem, scene, threads, out, env):
    return subprocess.Popen([mcdem, "run", str(scene), "--threads", str(threads), "--out",
                             str(out), "--overwrite"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, env=env, text=True)


def seconds_of(process, out):
    _, err = process.communicate()
    if process.returncode != 0:
        sys.exit(f"mcdem run exited with {process.returncode}: {err}")
    with open(out / "summary.toml", "rb") as f:
        run = tomllib.load(f)["run"]
    return run["seconds"], run["steps"], run["grains"]


def wait_until_stepping(out: Path, process, limit=120.0):
    """The load job has read its scene once its probes hold the row of step 0."""
    deadline = time.monotonic() + limit
    probes = out / "probes.csv"
    while time.monotonic() < deadline and process.poll() is None:
        if probes.exists() and probes.read_text().count("\n") >= 2:
            return
        time.sleep(0.05)
    sys.exit("the load job did not start stepping")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", type=Path)
    parser.add_argument("--mcdem", default=str(ROOT / "build" / "mcdem"))
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--jobs", type=int, default=1, help="load jobs beside the measured runs")
    parser.add_argument("--env", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args()
    if args.jobs < 1:
        parser.error("--jobs: at least one load job")

    env = dict(os.environ)
    for setting in args.env:
        key, _, value = setting.partition("=")
        env[key] = value
    scene = args.scene.resolve()
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="fair_share_") as scratch:
        scratch = Path(scratch)
        measured = scene_with_steps(scene, args.steps, scratch)
        # The load runs far longer than any measured run and is stopped when that one ends.
        load_scene = scene_with_steps(scene, 100 * args.steps, scratch)
        loads = []
        try:
            solo = {args.threads: [], 1: []}
            for _ in range(args.rounds):
                for threads in solo:
                    out = scratch / f"solo{threads}"
                    solo[threads].append(
                        seconds_of(start(args.mcdem, measured, threads, out, env), out))
            for job in range(args.jobs):
                load_out = scratch / f"load{job}"
                loads.append(start(args.mcdem, load_scene, args.threads, load_out, env))
                wait_until_stepping(load_out, loads[-1])
            loaded = {threads: [] for threads in solo}
            for _ in range(args.rounds):
                for threads in solo:
                    out = scratch / f"loaded{threads}"
                    loaded[threads].append(
                        seconds_of(start(args.mcdem, measured, threads, out, env), out))
            if any(load.poll() is not None for load in loads):
                sys.exit("a load job ended before the measured runs did: raise its steps")
        finally:
            for load in loads:
                load.send_signal(signal.SIGKILL)
                load.wait()
            measured.unlink(missing_ok=True)
            load_scene.unlink(missing_ok=True)

    _, steps, grains = solo[1][0]
    best = {threads: min(s for s, _, _ in runs) for threads, runs in solo.items()}
    best_loaded = {threads: min(s for s, _, _ in runs) for threads, runs in loaded.items()}
    rate = lambda seconds: steps * grains / seconds / 1e6
    print(f"{grains} grains, {steps} steps; {' '.join(args.env) or 'environment as given'}; "
          f"load average before: {load_before:.2f}")
    print("| run | seconds | M particle-steps/s | of solo |")
    print("|---|---|---|---|")
    for threads in solo:
        print(f"| {threads} thread(s) alone, fastest of {args.rounds} | {best[threads]:.3f} | "
              f"{rate(best[threads]):.2f} | 1 |")
    beside = (f"a {args.threads}-thread job" if args.jobs == 1 else
              f"{args.jobs} {args.threads}-thread jobs")
    for threads in solo:
        s = best_loaded[threads]
        print(f"| {threads} thread(s) beside {beside}, fastest of "
              f"{args.rounds} | {s:.3f} | "
              f"{rate(s):.2f} | {best[threads] / s:.3f} |")
    share = best[args.threads] / best_loaded[args.threads]
    against_one = best_loaded[1] / best_loaded[args.threads]
    print(f"\n{args.threads} threads loaded / alone: {share:.3f} (fair: {1 / (args.jobs + 1):.3f}; "
          f"at least 0.45 wanted beside one job); "
          f"{args.threads} threads loaded / 1 thread loaded (in speed): {against_one:.3f} "
          f"(at least 1 wanted)")


if __name__ == "__main__":
    main()
