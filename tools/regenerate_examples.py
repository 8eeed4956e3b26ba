#!/usr/bin/python3
"""Runs the examples whose output README.md and docs/user-guide.md show, and writes that output
into them, so that what the pages print is what this build prints.

    tools/regenerate_examples.py [--build DIR]

Each example fills the block between `<!-- begin example NAME (…) -->` and
`<!-- end example -->`:

- readme-first-scene (README.md): the README's first scene, run as the README says, with the
  line the run ends with and the last row of its probes;
- guide-summary (docs/user-guide.md): the table of where the time went, from a packing of
  `mcdem pack --count 20000 --seed 1` and 300 steps of its scene on one thread.

Every block names the commit, date and machine. tests/io/case_files_test.cpp runs the README's
first scene and checks it against the block, so a change of results shows there.
"""
import argparse
import datetime
import re
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))
from report import commit, machine  # noqa: E402  (the same words as docs/performance.md)


def run(command, cwd):
    done = subprocess.run(command, cwd=cwd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"regenerate_examples: {' '.join(map(str, command))} failed:\n{done.stderr}")
    return done.stdout


def first_toml_block(text):
    return text.split("```toml\n", 1)[1].split("```", 1)[0]


def provenance():
    return f"commit {commit()}, {datetime.date.today().isoformat()}, on {machine()}"


def paragraph(text):
    return textwrap.fill(text, width=100, break_on_hyphens=False)


def readme_first_scene(binary, folder, made_at):
    (folder / "drop.toml").write_text(first_toml_block((ROOT / "README.md").read_text()))
    ended = run([binary, "run", "drop.toml", "--threads", "1"], folder).splitlines()[0]
    last_row = (folder / "out" / "probes.csv").read_text().splitlines()[-1]
    return (f"    $ build/mcdem run drop.toml --threads 1\n    {ended}\n"
            f"    $ tail -1 out/probes.csv\n    {last_row}\n\n" +
            paragraph(f"(`build/mcdem` at {made_at}; the run goes on to print where its time "
                      f"went, by stage.)"))


def guide_summary(binary, folder, made_at):
    run([binary, "pack", "--count", "20000", "--seed", "1", "-o", "grains.data"], folder)
    scene = folder / "grains.toml"
    scene.write_text(re.sub(r"(?m)^steps = \d+$", "steps = 300", scene.read_text()))
    table = run([binary, "run", "grains.toml", "--threads", "1"], folder).splitlines()[1:]
    return (paragraph(f"From `mcdem pack --count 20000 --seed 1`, 300 steps of its scene on one "
                      f"thread ({made_at}):") + "\n\n" +
            "\n".join("    " + line for line in table))


EXAMPLES = {"readme-first-scene": (ROOT / "README.md", readme_first_scene),
            "guide-summary": (ROOT / "docs" / "user-guide.md", guide_summary)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", type=Path, default=ROOT / "build")
    binary = parser.parse_args().build.resolve() / "mcdem"
    # Before the first page changes, which would count as a change to the commit.
    made_at = provenance()
    for name, (page, example) in EXAMPLES.items():
        with tempfile.TemporaryDirectory() as scratch:
            block = example(binary, Path(scratch), made_at)
        text = page.read_text()
        begin = f"<!-- begin example {name} (tools/regenerate_examples.py writes this block) -->\n"
        end = "<!-- end example -->"
        if begin not in text:
            sys.exit(f"regenerate_examples: {page} has no block {name}")
        head, rest = text.split(begin, 1)
        # Blank lines around the block, so Markdown reads it as blocks of its own.
        page.write_text(head + begin + "\n" + block + "\n\n" + end + rest.split(end, 1)[1])
        print(f"regenerate_examples: wrote {name} into {page.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
