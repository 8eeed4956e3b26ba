#!/usr/bin/env python3
"""Fails when a loop the engine's speed rests on was compiled to scalar code. GCC's vectoriser
gives up on a loop without a word, and the code still runs and gives the same bits, only slower:
a contact law's loop that lost its vector form for one model (the multiple-contact model with
rolling resistance and a single material) once cost 18 % of that model's force stage unseen.

Each function whose name holds one of the patterns below is disassembled from the executable
(`objdump`), and its packed floating-point arithmetic (mulpd, vaddps, vsqrtpd, ...) is counted
against its scalar arithmetic (mulsd, vaddss, ...). A loop that vectorised has more packed than
scalar instructions (160 against 40 at the least in the -march=native build for AVX-512); one
that did not has none, or a few from straight-line code (23 against 152). tests/CMakeLists.txt
runs it on the release build for AVX-512 only, where every one of these loops vectorises: at -O1
nothing vectorises, for SSE alone GCC judges the law's loop not worth vectorising for any model,
and for AVX2 (-march=x86-64-v3) it leaves the same models' loops for several materials scalar,
whose pair constants it would gather.

  check_vector_loops.py EXECUTABLE
"""
import re
import subprocess
import sys

# The vector loops of the force stages (kernel/contact_batch.hpp, kernel/multi_contact.cpp),
# every instantiation of each.
VECTOR_LOOPS = ["evaluate_items", "accumulate_induced_sums"]

PACKED = re.compile(r"\sv?(mul|add|sub|div|sqrt|min|max)p[sd]\s")
SCALAR = re.compile(r"\sv?(mul|add|sub|div|sqrt|min|max)s[sd]\s")


def symbols(executable):
    listing = subprocess.run(["nm", executable], capture_output=True, text=True, check=True)
    names = []
    for line in listing.stdout.splitlines():
        fields = line.split()
        if len(fields) == 3 and fields[1] in "tTwW" and any(p in fields[2] for p in VECTOR_LOOPS):
            names.append(fields[2])
    return sorted(set(names))


def demangled(name):
    return subprocess.run(["c++filt", name], capture_output=True, text=True).stdout.strip()


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    executable = sys.argv[1]
    names = symbols(executable)
    if not names:
        sys.exit(f"check_vector_loops: no function of {VECTOR_LOOPS} in {executable}")
    scalar_loops = []
    for name in names:
        code = subprocess.run(["objdump", "-d", "--no-show-raw-insn", f"--disassemble={name}",
                               executable], capture_output=True, text=True, check=True).stdout
        packed, scalar = len(PACKED.findall(code)), len(SCALAR.findall(code))
        if packed <= scalar:
            scalar_loops.append(f"  {packed} packed, {scalar} scalar: {demangled(name)}")
    print(f"check_vector_loops: {len(names) - len(scalar_loops)} of {len(names)} functions "
          f"vectorised in {executable}")
    if scalar_loops:
        print("compiled to scalar code:\n" + "\n".join(scalar_loops), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
