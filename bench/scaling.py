#!/usr/bin/python3
"""Strong and weak scaling of `mcdem run` over 1..N threads, by stage.

    bench/scaling.py [--quick] [--mcdem build/mcdem] [--threads N] [--grains G]
                     [--grains-per-thread W] [--steps S] [--repeats R] [--work DIR]
                     [--png FILE] [--markdown FILE]

For the classical model (Hertz–Mindlin with damping and friction: the scene `mcdem pack` writes)
and the multiple-contact model with lagged coupling (the same scene with [model.multi_contact]):

- strong scaling: one packing of G grains (default 10⁵) on 1, 2, …, N threads (default: every
  core, os.cpu_count());
- weak scaling: W grains per thread (default 5·10⁴), W·t grains on t threads.

Each run is `mcdem run` for S steps (default 300), the fastest of R (default 3, alternating over
the thread counts), with OMP_PROC_BIND=close and OMP_PLACES=cores (one thread per core, the
threads side by side) unless they are set already. The times are the per-stage times of each
run's summary.toml. Prints, per model, tables of time, speed-up and efficiency for the total and
each stage; fits Amdahl's law T(p) = T1 (s + (1 − s)/p) to the strong-scaling totals and each
stage by least squares in (1, 1/p), and projects the speed-up on 8, 32 and 128 cores from the
fit; draws the speed-ups and the fits in one PNG (default WORK/scaling.png). The packings are
made once with `mcdem pack --seed 1` and kept in WORK (default build/scaling).

--quick: 4000 grains, 2000 per thread, 30 steps, one repetition, at most 2 threads, packings
without settling steps: checks the script end to end in under a minute; its numbers are not
for quoting.
"""
import argparse
import datetime
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
STAGES = ["neighbour", "contact_forces", "multi_contact", "integration", "walls", "output",
          "other"]
MODELS = {"classical": "", "lagged multiple-contact":
          "\n[model.multi_contact]\ncoupling = \"lagged\"\n"}
PROJECTED = [8, 32, 128]


def run(command, env=None):
    done = subprocess.run([str(c) for c in command], capture_output=True, text=True, env=env)
    if done.returncode != 0:
        sys.exit(f"scaling: `{' '.join(map(str, command))}` failed ({done.returncode}):\n"
                 f"{done.stdout}\n{done.stderr}")
    return done.stdout


def packing(mcdem, grains, work, settle_steps):
    """The scene of a packing of `grains` grains, made once."""
    data = work / f"pack-{grains}.data"
    scene = data.with_suffix(".toml")
    if not scene.exists():
        print(f"scaling: mcdem pack --count {grains}", flush=True)
        command = [mcdem, "pack", "--count", grains, "--seed", 1, "-o", data]
        if settle_steps is not None:
            command += ["--settle-steps", settle_steps]
        run(command)
    return scene


def model_scene(scene, model, steps):
    """The packing's scene with the model's table and `steps` steps, beside it."""
    text = scene.read_text()
    text = re.sub(r"^\s*(steps|duration)\s*=.*$", "", text, flags=re.M)
    text = re.sub(r"^\[time\]\s*$", f"[time]\nsteps = {steps}", text, count=1, flags=re.M)
    name = "multi" if MODELS[model] else "classical"
    copy = scene.with_name(f"{scene.stem}-{name}-{steps}.toml")
    copy.write_text(text + MODELS[model])
    return copy


def timed_run(mcdem, scene, threads, out, env):
    run([mcdem, "run", scene, "--threads", threads, "--out", out, "--overwrite"], env=env)
    with open(out / "summary.toml", "rb") as f:
        summary = tomllib.load(f)
    times = {stage: summary["stages"][stage]["seconds"] for stage in STAGES}
    times["total"] = summary["run"]["seconds"]
    return times


def fastest(runs):
    """The repetition with the shortest total, with its own stages, so they add up to it."""
    return min(runs, key=lambda t: t["total"])


def amdahl(threads, seconds):
    """Least squares of T(p) = a + b/p; returns (serial fraction s, T1 = a + b)."""
    n = len(threads)
    x = [1.0 / p for p in threads]
    mean_x, mean_y = sum(x) / n, sum(seconds) / n
    sxx = sum((xi - mean_x) ** 2 for xi in x)
    if n < 2 or sxx == 0.0:
        return float("nan"), seconds[0]
    b = sum((xi - mean_x) * (yi - mean_y) for xi, yi in zip(x, seconds)) / sxx
    a = mean_y - b * mean_x
    total = a + b
    return (a / total if total > 0 else float("nan")), total


def projected(serial, cores):
    s = min(max(serial, 0.0), 1.0)
    return 1.0 / (s + (1.0 - s) / cores)


def cell(seconds, base, threads=None):
    if seconds <= 0.0:
        return "–"
    speed_up = base / seconds
    if threads is None:
        return f"{seconds:.3g} ({speed_up:.2f})"
    return f"{seconds:.3g} ({speed_up:.2f}, {100 * speed_up / threads:.0f} %)"


def strong_table(model, grains, results):
    threads = sorted(results)
    base = results[1]
    lines = [f"**{model}, strong scaling, {grains} grains**: seconds (speed-up, efficiency)",
             "", "| threads | total | " + " | ".join(STAGES) + " |",
             "|---|" + "---|" * (len(STAGES) + 1)]
    for p in threads:
        r = results[p]
        lines.append(f"| {p} | {cell(r['total'], base['total'], p)} | " +
                     " | ".join(cell(r[s], base[s], p) for s in STAGES) + " |")
    serial, t1 = amdahl(threads, [results[p]["total"] for p in threads])
    lines += ["", f"Amdahl fit of the total: serial fraction s = {serial:.3f} (T1 = {t1:.3g} s); "
              "projected speed-up " + ", ".join(
                  f"{projected(serial, c):.1f} on {c} cores" for c in PROJECTED) + "."]
    if not 0.0 <= serial <= 1.0:
        lines.append("The fit is outside [0, 1]: the times do not follow Amdahl's law, as when "
                     "other jobs hold the cores; the projection takes s within [0, 1].")
    per_stage = []
    for stage in STAGES:
        if base[stage] > 0.0:
            s, _ = amdahl(threads, [results[p][stage] for p in threads])
            per_stage.append(f"{stage} {s:.3f}")
    lines += [f"Serial fraction by stage: {', '.join(per_stage)}.", ""]
    return "\n".join(lines), serial


def weak_table(model, per_thread, results):
    threads = sorted(results)
    base = results[1]
    lines = [f"**{model}, weak scaling, {per_thread} grains per thread**: seconds (efficiency "
             "T1/Tp)", "", "| threads | grains | total | " + " | ".join(STAGES) + " |",
             "|---|---|" + "---|" * (len(STAGES) + 1)]
    for p in threads:
        r = results[p]
        lines.append(f"| {p} | {p * per_thread} | {cell(r['total'], base['total'])} | " +
                     " | ".join(cell(r[s], base[s]) for s in STAGES) + " |")
    return "\n".join(lines + [""])


def draw(png, strong, weak, serial, grains, per_thread):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5))
    most = max(PROJECTED)
    cores = [1, 2, 4, 8, 16, 32, 64, 128]
    left.plot(cores, cores, color="0.7", linestyle=":", label="ideal")
    for model, results in strong.items():
        threads = sorted(results)
        speed_up = [results[1]["total"] / results[p]["total"] for p in threads]
        line, = left.plot(threads, speed_up, "o", label=f"{model}, measured")
        s = serial[model]
        if s == s:  # not NaN
            fit = [projected(s, c) for c in cores]
            left.plot(cores, fit, "-", color=line.get_color(),
                      label=f"{model}, Amdahl s = {s:.3f}")
    left.set(xscale="log", yscale="log", xlabel="threads (cores)", ylabel="speed-up",
             title=f"strong scaling, {grains} grains", xlim=(1, most), ylim=(1, most))
    left.legend(fontsize=8)
    for model, results in weak.items():
        threads = sorted(results)
        right.plot(threads, [results[1]["total"] / results[p]["total"] for p in threads], "o-",
                   label=model)
    right.axhline(1.0, color="0.7", linestyle=":")
    right.set(xlabel="threads (cores)", ylabel="efficiency T1 / Tp",
              title=f"weak scaling, {per_thread} grains per thread", ylim=(0, 1.2),
              xticks=sorted(next(iter(weak.values()))))
    right.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(png, dpi=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--mcdem", default=str(ROOT / "build" / "mcdem"))
    parser.add_argument("--threads", type=int, default=os.cpu_count())
    parser.add_argument("--grains", type=int)
    parser.add_argument("--grains-per-thread", type=int)
    parser.add_argument("--steps", type=int)
    parser.add_argument("--repeats", type=int)
    parser.add_argument("--work", type=Path, default=ROOT / "build" / "scaling")
    parser.add_argument("--png", type=Path)
    parser.add_argument("--markdown", type=Path, help="also write the tables to this file")
    args = parser.parse_args()
    quick = args.quick
    grains = args.grains or (4000 if quick else 100000)
    per_thread = args.grains_per_thread or (2000 if quick else 50000)
    steps = args.steps or (30 if quick else 300)
    repeats = args.repeats or (1 if quick else 3)
    most = min(args.threads, 2) if quick else args.threads
    settle = 0 if quick else None
    work = args.work / ("quick" if quick else "full")
    work.mkdir(parents=True, exist_ok=True)
    png = args.png or work / "scaling.png"

    env = dict(os.environ)
    env.setdefault("OMP_PROC_BIND", "close")
    env.setdefault("OMP_PLACES", "cores")
    load_before = os.getloadavg()[0]
    thread_counts = list(range(1, most + 1))
    strong_scene = packing(args.mcdem, grains, work, settle)
    weak_scenes = {p: packing(args.mcdem, p * per_thread, work, settle) for p in thread_counts}

    strong, weak, serial, text = {}, {}, {}, []
    for model in MODELS:
        scene = model_scene(strong_scene, model, steps)
        runs = {p: [] for p in thread_counts}
        for _ in range(repeats):  # alternating over the thread counts
            for p in thread_counts:
                print(f"scaling: {model}, {grains} grains, {p} threads", flush=True)
                runs[p].append(timed_run(args.mcdem, scene, p, work / "out", env))
        strong[model] = {p: fastest(r) for p, r in runs.items()}
        runs = {p: [] for p in thread_counts}
        for _ in range(repeats):
            for p in thread_counts:
                print(f"scaling: {model}, {p * per_thread} grains, {p} threads", flush=True)
                scene = model_scene(weak_scenes[p], model, steps)
                runs[p].append(timed_run(args.mcdem, scene, p, work / "out", env))
        weak[model] = {p: fastest(r) for p, r in runs.items()}
        table, serial[model] = strong_table(model, grains, strong[model])
        text += [table, weak_table(model, per_thread, weak[model])]

    header = (f"`bench/scaling.py{' --quick' if quick else ''}`, {datetime.date.today()}, "
              f"{os.cpu_count()} cores ({machine()}), load average {load_before:.2f} before; "
              f"{steps} steps, fastest of {repeats}; OMP_PROC_BIND={env['OMP_PROC_BIND']}, "
              f"OMP_PLACES={env['OMP_PLACES']}.\n")
    report = header + "\n" + "\n".join(text)
    print("\n" + report)
    draw(png, strong, weak, serial, grains, per_thread)
    print(f"scaling: drew {png}")
    if args.markdown:
        args.markdown.write_text(report)


def machine():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


if __name__ == "__main__":
    main()
