#!/usr/bin/env python3
"""Replays the corpus of hostile inputs in tests/hostile against `mcdem` and fails on any exit
status other than 0 (ran) or 2 (refused), on any signal, and on any run over the time or memory
limit (30 s and 3 GiB by default). The memory is checked as the peak resident size of each run
and, unless --no-address-limit, enforced as an address-space limit (RLIMIT_AS), so a run that
tries to take more fails to allocate instead of swapping; sanitizer builds reserve terabytes of
address space for their shadow memory and need --no-address-limit.

The corpus:
  scenes/*.toml        each checked (`mcdem check`) and run (`mcdem run --out ...`)
  commands.txt         one command line per line, `name: arguments`
  checkpoints.txt      edits of a checkpoint of scenes/valid.toml, each restarted from:
                       `name: dataset operation index [value]` with the operations set, add,
                       negate, truncate and extend (needs h5py; skipped, and said so, without)
The other files are particle files the scenes and commands name. Every case runs in a fresh
copy of the corpus folder, so no case sees another's output.
"""
import argparse
import os
import resource
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ACCEPTED = (0, 2)


def limits(memory_bytes):
    def apply():
        if memory_bytes is not None:
            resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    return apply


def run(mcdem, arguments, folder, seconds, memory_bytes):
    """(exit status or -signal, wall seconds, peak resident MiB, stderr's last line)"""
    start = time.monotonic()
    with open(folder / "stderr.txt", "wb") as err, open(os.devnull, "wb") as out:
        process = subprocess.Popen([str(mcdem)] + arguments, cwd=folder, stdout=out, stderr=err,
                                   preexec_fn=limits(memory_bytes))
        deadline = start + seconds
        while True:
            pid, raw, usage = os.wait4(process.pid, os.WNOHANG)
            if pid != 0:
                break
            if time.monotonic() > deadline:
                process.send_signal(signal.SIGKILL)
                pid, raw, usage = os.wait4(process.pid, 0)
                return "timeout", time.monotonic() - start, usage.ru_maxrss / 1024, ""
            time.sleep(0.005)
    status = os.waitstatus_to_exitcode(raw)
    lines = (folder / "stderr.txt").read_text(errors="replace").strip().splitlines()
    return status, time.monotonic() - start, usage.ru_maxrss / 1024, lines[-1] if lines else ""


def edit_checkpoint(source, target, spec):
    import h5py
    import numpy

    shutil.copy(source, target)
    dataset, operation, *rest = spec.split()
    with h5py.File(target, "r+") as f:
        values = f[dataset][()]
        flat = values.reshape(-1) if values.ndim > 0 else values
        index = int(rest[0]) if rest else 0
        if operation == "set":
            flat[index] = float(rest[1]) if values.dtype.kind == "f" else int(rest[1])
        elif operation == "add":
            flat[index] += type(flat[index].item())(rest[1])
        elif operation == "negate":
            flat[index] = -flat[index]
        elif operation == "truncate":
            values = values[:-1]
        elif operation == "extend":
            values = numpy.concatenate([values, values[:1]])
        else:
            raise ValueError(f"unknown operation {operation}")
        del f[dataset]
        f[dataset] = values


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mcdem", required=True, type=Path)
    parser.add_argument("--corpus", type=Path,
                        default=Path(__file__).resolve().parent.parent / "tests" / "hostile")
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--memory-gib", type=float, default=3.0)
    parser.add_argument("--no-address-limit", action="store_true",
                        help="check the peak resident size only (for sanitizer builds)")
    args = parser.parse_args()
    mcdem = args.mcdem.resolve()
    most_mib = args.memory_gib * 1024
    memory = None if args.no_address_limit else int(args.memory_gib * 1024 ** 3)

    cases = []
    for scene in sorted((args.corpus / "scenes").glob("*.toml")):
        name = scene.stem
        cases.append((f"check {name}", ["check", f"scenes/{scene.name}"]))
        cases.append((f"run {name}", ["run", f"scenes/{scene.name}"]))
    for line in (args.corpus / "commands.txt").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, command = line.split(":", 1)
            cases.append((name.strip(), shlex.split(command)))

    failures = []
    with tempfile.TemporaryDirectory(prefix="mcdem_hostile_") as scratch:
        scratch = Path(scratch)
        checkpoint = None
        try:
            import h5py  # noqa: F401
            folder = scratch / "checkpoint"
            shutil.copytree(args.corpus, folder)
            status = run(mcdem, ["run", "scenes/valid.toml", "--out", "made"], folder,
                         args.seconds, memory)[0]
            if status != 0:
                failures.append(f"making the checkpoint: scenes/valid.toml exited {status}")
            checkpoint = folder / "made" / "checkpoint.h5"
        except ImportError:
            print("replay_hostile: no h5py, the checkpoint edits are skipped")
        if checkpoint is not None:
            for line in (args.corpus / "checkpoints.txt").read_text().splitlines():
                if line.strip() and not line.startswith("#"):
                    name, spec = line.split(":", 1)
                    cases.append((f"restart {name.strip()}", spec.strip()))

        for number, (name, command) in enumerate(cases):
            folder = scratch / f"case-{number}"
            shutil.copytree(args.corpus, folder)
            if isinstance(command, str):  # a checkpoint edit
                edit_checkpoint(checkpoint, folder / "edited.h5", command)
                command = ["run", "scenes/valid.toml", "--out", "continued", "--restart",
                           "edited.h5"]
            status, seconds, resident, last = run(mcdem, command, folder, args.seconds, memory)
            if status in ACCEPTED and resident > most_mib:
                status = f"{resident:.0f} MiB"
            verdict = "ok" if status in ACCEPTED else "FAIL"
            print(f"{verdict:4} {name:40} exit {status!s:8} {seconds:6.2f} s {resident:7.1f} MiB"
                  f"  {last[:110]}")
            if status not in ACCEPTED:
                failures.append(f"{name}: exit {status} ({shlex.join(command)}): {last}")
            shutil.rmtree(folder)

    print(f"replay_hostile: {len(cases)} cases, {len(failures)} failures")
    for failure in failures:
        print("  " + failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
