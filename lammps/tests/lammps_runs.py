"""Runs LAMMPS decks and mcdem scenes for the tests of lammps/tests/ and reads what they write."""
import os
import subprocess


def run_lammps(launcher, deck, folder, ranks=1, variables=None, check=True):
    """Runs `deck` (text) in `folder` with `ranks` MPI ranks; returns the completed process."""
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "in.deck")
    with open(path, "w") as f:
        f.write(deck)
    command = [os.path.abspath(launcher), "-in", "in.deck", "-log", "log.lammps", "-screen", "none"]
    for name, value in (variables or {}).items():
        command += ["-var", name, str(value)]
    if ranks > 1:
        command = ["mpirun", "--oversubscribe", "--allow-run-as-root", "-np", str(ranks)] + command
    done = subprocess.run(command, cwd=folder, capture_output=True, text=True, timeout=600)
    if check and done.returncode != 0:
        log = open(os.path.join(folder, "log.lammps")).read() if os.path.exists(
            os.path.join(folder, "log.lammps")) else ""
        raise RuntimeError(f"{' '.join(command)} exited {done.returncode}:\n{done.stdout}\n"
                           f"{done.stderr}\n{log[-3000:]}")
    return done


def read_dump(path):
    """The frames of a `dump custom` file sorted by id: {step: {column: [values by atom]}}."""
    frames = {}
    with open(path) as f:
        lines = f.read().split("\n")
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            count = int(lines[k + 3])
            columns = lines[k + 8].split()[2:]
            rows = [list(map(float, line.split())) for line in lines[k + 9:k + 9 + count]]
            rows.sort(key=lambda r: r[0])
            frames[step] = {c: [r[i] for r in rows] for i, c in enumerate(columns)}
            k += 9 + count
        else:
            k += 1
    return frames
