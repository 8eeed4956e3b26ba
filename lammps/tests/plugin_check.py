#!/usr/bin/python3
"""mcdem_plugin.so loaded into Debian's LAMMPS as the PLUGIN package loads a plugin
(tests/plugin_loader.cpp) runs examples/in.hydrogel-multicontact for 50 steps at 2 ranks and
writes the same plate positions and forces as lmp_mcdem, to the last digit: the same code,
reached through the plugin's registration instead of the launcher's.
Usage: plugin_check.py LOADER PLUGIN LMP_MCDEM WORK_FOLDER
"""
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DECK = os.path.join(ROOT, "lammps", "examples", "in.hydrogel-multicontact")
DATA = os.path.join(ROOT, "cases", "hydrogel-compression", "data", "hydrogel-514.data")


def run(command, folder):
    os.makedirs(folder, exist_ok=True)
    mpi = ["mpirun", "--oversubscribe", "--allow-run-as-root", "-np", "2"]
    subprocess.run(mpi + command + ["-in", DECK, "-var", "data", DATA, "-var", "steps", "50",
                                    "-var", "every", "1", "-screen", "none", "-log", "log"],
                   cwd=folder, check=True, capture_output=True, timeout=300)
    return open(os.path.join(folder, "wall.txt")).read()


def main():
    loader, plugin, launcher, work = (os.path.abspath(a) for a in sys.argv[1:5])
    through_plugin = run([loader, plugin], os.path.join(work, "plugin"))
    through_launcher = run([launcher], os.path.join(work, "launcher"))
    rows = through_plugin.count("\n") - 1
    print(f"{rows} rows of plate position and force")
    assert rows == 51, f"the plugin's run wrote {rows} rows, not 51"
    assert through_plugin == through_launcher, "the plugin's run differs from the launcher's"


if __name__ == "__main__":
    main()
