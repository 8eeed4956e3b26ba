#!/usr/bin/python3
"""What accuracy costs in time: runs a converged reference and a grid of cheaper settings for two
compressions with the multiple-contact model, measures each run's wall time and its error against
the reference, and writes a table and a log-log figure of error against wall time with the Pareto
front marked.

    bench/accuracy_cost/accuracy_cost.py [--quick] [--out DIR] [--runs RUNS] [--mcdem PATH]
        [--threads N] [--cases hydrogel,packing] [--replot]

Cases: `hydrogel`, the first loading of cases/hydrogel-compression/multicontact.toml (514 grains,
the plate 30.1 mm down in 0.3 s); `packing`, a dense polydisperse packing (radii 3:1) poured and
settled by mcdem itself, then compressed slowly by a plate. Settings: the time step as a fraction
of the safe bound (`mcdem check`), lagged coupling against iterated coupling at several
tolerances and sweep caps, under-relaxation, the precision of the induced sums (double or
mixed), the neighbour skin, a fixed candidate gap, and the classical model.

Errors against the reference: the peak plate force, the force-displacement curve (relative L2
on the reference's displacement samples), the contact forces at the largest compression matched
by grain pair (relative L2, a pair missing on one side counts as force zero) and the
Kolmogorov-Smirnov distance between the distributions of f/<f>.

How far the errors can be trusted: the skin variants differ from their base run only in the
order of their sums (the skin decides when rebuilds reorder the grains), which gives the rounding
floor; the same coupling as the reference at twice its dt estimates the reference's own error.

Writes into DIR (default bench/accuracy_cost/results, with --quick out/accuracy_cost-quick):
accuracy_cost.csv, accuracy_cost.md and accuracy_cost.png; the runs themselves go to RUNS
(default out/accuracy_cost/runs or out/accuracy_cost-quick/runs) with study.json, from which
--replot redraws the table and the figure. --quick runs tiny versions of both cases and exits
non-zero when the pipeline is wrong: the reference against a rerun of itself must give zero
error, every error must be finite, a time step four times finer must be at least twice as
accurate, mixed-precision sums must be as accurate as double ones at the same dt, and the
classical model must be far from the reference. Needs numpy, h5py, matplotlib.
"""
import argparse
import csv
import dataclasses
import json
import math
import os
import re
import resource
import subprocess
import sys
import time
import tomllib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
HYDROGEL = os.path.join(ROOT, "cases", "hydrogel-compression")


@dataclasses.dataclass
class Setting:
    label: str
    family: str
    fraction: float  # of the safe time step
    coupling: str = "lagged"  # "lagged", "iterated" or "classical" (model off)
    tolerance: float | None = None
    max_sweeps: int | None = None
    relaxation: float | None = None
    skin: float | None = None  # × mean radius; None: the engine's default (0.1)
    gap: float | None = None  # × mean radius, fixed; None: the engine's growing gap
    dt: float | None = None  # [s], instead of the fraction
    precision: str = "double"  # of the induced sums: "double" or "mixed"


@dataclasses.dataclass
class Case:
    name: str
    title: str
    scene: dict  # the scene without time, output and the knobs under study
    duration: float  # [s] of the compression
    mean_radius: float  # [m], the unit of skin and gap
    reference: Setting
    grid: list
    safe_dt: float = 0.0


# ---------------------------------------------------------------------------------------------
# Scenes


def toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {toml_value(v)}" for k, v in value.items()) + " }"
    raise TypeError(f"no TOML for {value!r}")


def toml_text(table, prefix=""):
    """TOML for a dict of the shapes scenes use: plain keys, tables, arrays of tables."""
    def is_table_array(v):
        return isinstance(v, list) and v and all(isinstance(x, dict) for x in v)
    lines = [f"{k} = {toml_value(v)}" for k, v in table.items()
             if not isinstance(v, dict) and not is_table_array(v)]
    for k, v in table.items():
        name = f"{prefix}{k}"
        if isinstance(v, dict):
            lines += ["", f"[{name}]", toml_text(v, name + ".")]
        elif is_table_array(v):
            for entry in v:
                lines += ["", f"[[{name}]]", toml_text(entry, name + ".")]
    return "\n".join(lines).strip("\n")


def scene_for(case, setting, probe_rows=200):
    """The case's scene with a setting's knobs, the number of steps and the output filled in."""
    scene = json.loads(json.dumps(case.scene))
    steps = steps_for(case, setting)
    model = scene.setdefault("model", {})
    if setting.skin is not None:
        model["skin"] = setting.skin * case.mean_radius
    if setting.coupling == "classical":
        model.pop("multi_contact", None)
    else:
        mc = model["multi_contact"]
        mc["coupling"] = setting.coupling
        for key in ("tolerance", "max_sweeps", "relaxation"):
            if getattr(setting, key) is not None:
                mc[key] = getattr(setting, key)
        if setting.gap is not None:
            mc["gap"] = setting.gap * case.mean_radius
        if setting.precision != "double":
            mc["precision"] = setting.precision
    scene["time"] = {"dt": case.duration / steps, "steps": steps}
    # Frames at step 0 and the last step only: the loading ends at the largest compression.
    scene["output"] = {"every": max(1, steps // probe_rows),
                       "frames": {"every": steps, "fields": ["contacts"]}}
    return scene, steps


def steps_for(case, setting):
    """Steps of the compression at a time step of at most the setting's, rounded so that every
    run ends exactly at the largest compression."""
    dt = setting.dt if setting.dt is not None else setting.fraction * case.safe_dt * (1 - 1e-6)
    return math.ceil(case.duration / dt * (1 - 1e-12))


def resolved_setup(mcdem, scene_path):
    """The safe time step and the mean radius, as `mcdem check` resolves them."""
    text = subprocess.run([mcdem, "check", scene_path], check=True, capture_output=True,
                          text=True).stdout
    bound = re.search(r"of the safe bound ([0-9.eE+-]+) s", text)
    mean = re.search(r"\(mean ([0-9.eE+-]+) m\)", text)
    if not bound or not mean:
        sys.exit(f"accuracy_cost: no safe bound or mean radius in `mcdem check {scene_path}`:"
                 f"\n{text}")
    return float(bound.group(1)), float(mean.group(1))


def hydrogel_case(quick):
    scene = tomllib.load(open(os.path.join(HYDROGEL, "multicontact.toml"), "rb"))
    scene["particles"]["file"] = os.path.join(HYDROGEL, scene["particles"]["file"])
    top = next(w for w in scene["walls"] if w["name"] == "top")
    start, lowest = top["motion"]["points"][0], top["motion"]["points"][1]
    load_time = top["motion"]["times"][1]
    # The first loading at the case's plate speed; the quick mode stops after a tenth of it.
    duration = load_time / 10 if quick else load_time
    depth = (start[2] - lowest[2]) * duration / load_time
    top["motion"] = steady_descent(start, depth, duration)
    for key in ("time", "output"):
        scene.pop(key, None)
    title = (f"hydrogel, 514 grains, plate {1e3 * depth:.1f} mm down in {duration:g} s")
    case_dt = tomllib.load(open(os.path.join(HYDROGEL, "multicontact.toml"), "rb"))["time"]["dt"]
    return Case("hydrogel", title, scene, duration, 0.0, *grid_for(quick, case_dt))


def steady_descent(start, depth, duration):
    """A plate program that goes on past the end of the run at the same speed: were the last knot
    at the last step, the plate would stop there or not depending on how t = n dt rounds, and the
    damping force it feels would jump with it."""
    return {"times": [0.0, 2 * duration],
            "points": [list(start), [start[0], start[1], start[2] - 2 * depth]]}


def grid_for(quick, case_dt=None):
    """The reference and the cheaper settings (time steps as fractions of the safe bound; skin
    and gap in mean radii). A run costs in proportion to its steps, so the grid is dense where
    steps are few: the knobs other than dt are varied at a quarter of the safe bound."""
    if quick:
        reference = Setting("reference", "reference", 1 / 8, "iterated", 1e-8, 500)
        return reference, [
            Setting("reference rerun", "reference", 1 / 8, "iterated", 1e-8, 500),
            Setting("dt 1/4 lagged", "dt, lagged", 1 / 4),
            Setting("dt 1/4 lagged mixed", "dt, lagged, mixed", 1 / 4, precision="mixed"),
            Setting("dt 1 lagged", "dt, lagged", 1.0),
            Setting("dt 1/4 iterated 1e-4", "dt, iterated 1e-4", 1 / 4, "iterated", 1e-4),
            Setting("dt 1/4 skin 0.5", "skin", 1 / 4, skin=0.5),
            Setting("dt 1/4 classical", "classical model", 1 / 4, "classical"),
        ]
    fractions = {"1": 1.0, "1/2": 0.5, "1/4": 0.25, "1/8": 0.125, "1/16": 0.0625}
    reference = Setting("reference", "reference", fractions["1/16"], "iterated", 1e-8, 500)
    grid = [Setting(f"dt {n} lagged", "dt, lagged", fractions[n])
            for n in ("1", "1/2", "1/4", "1/8", "1/16")]
    grid += [Setting(f"dt {n} lagged mixed", "dt, lagged, mixed", fractions[n],
                     precision="mixed") for n in ("1", "1/4", "1/16")]
    if case_dt is not None:
        grid.append(Setting(f"case file: dt {case_dt:g} s lagged", "the case file's setting",
                            0.0, dt=case_dt))
    # At twice the reference's dt, the same coupling tells how converged the reference is.
    grid += [Setting(f"dt {n} iterated 1e-8", "dt, iterated 1e-8", fractions[n], "iterated",
                     1e-8, 500) for n in ("1", "1/8")]
    grid += [Setting(f"dt {n} iterated 1e-4", "dt, iterated 1e-4", fractions[n], "iterated",
                     1e-4) for n in ("1", "1/2", "1/4", "1/8")]
    grid += [Setting(f"dt {n} iterated 1e-4 mixed", "dt, iterated 1e-4, mixed", fractions[n],
                     "iterated", 1e-4, precision="mixed") for n in ("1", "1/4")]
    grid += [Setting(f"dt 1/4 iterated {t:g}", "tolerance", 0.25, "iterated", t)
             for t in (1e-3, 1e-6)]
    # A fixed number of sweeps: the tolerance is out of reach, so the cap decides.
    grid += [Setting(f"dt {n} 2 sweeps", "2 sweeps", fractions[n], "iterated", 1e-15, 2)
             for n in ("1", "1/4")]
    grid += [Setting("dt 1/4 iterated 1e-6 relax 0.7", "relaxation", 0.25, "iterated", 1e-6,
                     relaxation=0.7)]
    grid += [Setting(f"dt 1/4 skin {k:g}", "skin", 0.25, skin=k) for k in (0.02, 0.05, 0.3, 1.0)]
    grid += [Setting(f"dt 1/4 gap {g:g}", "gap (fixed)", 0.25, gap=g) for g in (0.01, 0.05, 0.2)]
    grid += [Setting(f"dt {n} classical", "classical model", fractions[n], "classical")
             for n in ("1", "1/4")]
    return reference, grid


# The packing case: hydrogel-like grains (so the model is used as validated, ν = 0.5), radii
# uniform over 3:1, a frictional contact, poured into a square box under gravity.
PACKING = {
    "grains": 400, "quick_grains": 60, "radii": (0.005, 0.015), "seed": 8,
    "restitution": 0.5, "friction": 0.3, "pour_friction": 0.0,
    "pour_restitution": 0.2, "box_width": 0.16, "strain": 0.15,
    # The plate goes down 15 % of the packing's height in 0.25 s (quick: the first tenth of that),
    # the hydrogel case's strain rate (0.6 /s): an inertial number of order 1e-3, quasi-static.
    "duration": 0.25, "quick_duration": 0.025, "pour_time": 0.8, "quick_pour_time": 0.6,
}


def packing_materials(friction, restitution):
    return {
        "gravity": [0.0, 0.0, -9.81],
        "model": {"damping": True, "friction": True, "rolling": False,
                  "multi_contact": {"geometric_factor": 1.125}},
        "materials": [{"name": "grain", "youngs_modulus": 23.3e3, "poisson_ratio": 0.5,
                       "density": 11.5},
                      {"name": "wall", "youngs_modulus": 50e6, "poisson_ratio": 0.5}],
        "interactions": [{"materials": ["grain", "grain"], "restitution": restitution,
                          "friction": friction},
                         {"materials": ["grain", "wall"], "restitution": restitution,
                          "friction": friction}],
    }


def box_walls(width, height):
    walls = [("left", [0, 0, 0], [1, 0, 0]), ("right", [width, 0, 0], [-1, 0, 0]),
             ("front", [0, 0, 0], [0, 1, 0]), ("back", [0, width, 0], [0, -1, 0]),
             ("floor", [0, 0, 0], [0, 0, 1]), ("top", [0, 0, height], [0, 0, -1])]
    return [{"name": n, "point": [float(c) for c in p], "normal": [float(c) for c in m],
             "material": "wall"} for n, p, m in walls]


def loose_packing(count, width, seed):
    """Random sequential addition: grains at random places in the box, none overlapping, largest
    first so the small ones fill the holes; the box is as tall as a loose fill needs."""
    rng = np.random.default_rng(seed)
    low, high = PACKING["radii"]
    radii = np.sort(rng.uniform(low, high, count))[::-1]
    height = 4 / 3 * math.pi * np.sum(radii**3) / (0.25 * width * width)
    centres = np.zeros((0, 3))
    placed = []
    for r in radii:
        for _ in range(100000):
            c = rng.uniform([r, r, r], [width - r, width - r, height - r])
            if len(placed) == 0 or np.all(np.linalg.norm(centres - c, axis=1)
                                          > np.array(placed) + r + 1e-4):
                centres = np.vstack([centres, c])
                placed.append(r)
                break
        else:
            sys.exit("accuracy_cost: no room for the loose packing; widen the box")
    return centres, np.array(placed), height


def packing_case(mcdem, runs_dir, quick, threads):
    """Pours the loose packing into the box and lets it settle with the study's own model
    (lagged, at half the safe time step: only the end state matters), then returns the
    compression of the settled packing as a case."""
    folder = os.path.join(runs_dir, "packing", "pour")
    os.makedirs(folder, exist_ok=True)
    count = PACKING["quick_grains" if quick else "grains"]
    width = PACKING["box_width"] / (2 if quick else 1)
    centres, radii, height = loose_packing(count, width, PACKING["seed"])
    loose = os.path.join(folder, "loose.csv")
    np.savetxt(loose, np.column_stack([centres, radii]), delimiter=",", fmt="%.9g",
               header="x,y,z,r", comments="")
    # Frictionless, strongly damped grains pour into a dense packing and come to rest quickly;
    # the compression has friction and the case's restitution.
    scene = packing_materials(PACKING["pour_friction"], PACKING["pour_restitution"])
    scene["particles"] = {"file": loose, "material": "grain"}
    scene["walls"] = box_walls(width, height + PACKING["radii"][1])
    pour_time = PACKING["quick_pour_time" if quick else "pour_time"]
    case = Case("packing", "", scene, pour_time, 0.0, Setting("pour", "pour", 0.5), [])
    resolve(mcdem, case, folder)
    pour, steps = scene_for(case, case.reference, probe_rows=20)
    pour["output"]["frames"]["fields"] = ["position"]
    scene_path = os.path.join(folder, "scene.toml")
    open(scene_path, "w").write(toml_text(pour) + "\n")
    subprocess.run([mcdem, "run", scene_path, "--out", folder, "--threads", str(threads),
                    "--overwrite"],
                   check=True, stdout=subprocess.DEVNULL)
    import h5py
    with h5py.File(os.path.join(folder, "frames.h5"), "r") as f:
        last = len(f["step"]) - 1
        x = f["particles/position"][last]
        r = f["particles/radius"][:]
    probes = read_csv_columns(os.path.join(folder, "probes.csv"))
    settled = os.path.join(folder, "settled.csv")
    np.savetxt(settled, np.column_stack([x, r]), delimiter=",", fmt="%.17g",
               header="x,y,z,r", comments="")
    top = float(np.max(x[:, 2] + r))
    fill = solid_fraction(x, r, width, top)
    print(f"packing: {count} grains poured and settled in {pour_time} s ({steps} steps), "
          f"top at {1e3 * top:.1f} mm, packing fraction {fill:.3f}, kinetic energy at the end "
          f"{probes['kinetic_energy'][-1]:.3g} J", file=sys.stderr)
    duration = PACKING["quick_duration" if quick else "duration"]
    depth = PACKING["strain"] * top * duration / PACKING["duration"]
    scene = packing_materials(PACKING["friction"], PACKING["restitution"])
    scene["particles"] = {"file": settled, "material": "grain"}
    scene["walls"] = box_walls(width, top)
    scene["walls"][-1]["motion"] = steady_descent([0.0, 0.0, top], depth, duration)
    del scene["walls"][-1]["point"]
    title = (f"dense packing, {count} grains, radii 3:1, φ = {fill:.2f}, plate "
             f"{1e3 * depth:.1f} mm down in {duration:g} s")
    return Case("packing", title, scene, duration, 0.0, *grid_for(quick))


def solid_fraction(x, r, width, top, samples=20000):
    """The share of the box's interior covered by grains, away from the walls and the rough top
    surface where a packing is looser than in the bulk."""
    margin = 2 * PACKING["radii"][1]
    rng = np.random.default_rng(1)
    points = rng.uniform([margin, margin, margin], [width - margin, width - margin, top - margin],
                         (samples, 3))
    inside = np.zeros(samples, dtype=bool)
    for centre, radius in zip(x, r):
        inside |= np.sum((points - centre) ** 2, axis=1) < radius * radius
    return float(inside.mean())


def resolve(mcdem, case, folder):
    """Sets the case's safe time step and mean radius from `mcdem check` of its scene, given a
    time step below any bound the case can have."""
    probe = json.loads(json.dumps(case.scene))
    probe["time"] = {"dt": 1e-9, "steps": 1}
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "check.toml")
    open(path, "w").write(toml_text(probe) + "\n")
    case.safe_dt, case.mean_radius = resolved_setup(mcdem, path)


# ---------------------------------------------------------------------------------------------
# Runs and what they measure


def read_csv_columns(path):
    rows = list(csv.DictReader(open(path)))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def run_setting(mcdem, case, setting, runs_dir, threads):
    folder = os.path.join(runs_dir, case.name, re.sub(r"[^A-Za-z0-9.]+", "_", setting.label))
    os.makedirs(folder, exist_ok=True)
    scene, steps = scene_for(case, setting)
    path = os.path.join(folder, "scene.toml")
    open(path, "w").write(toml_text(scene) + "\n")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run([mcdem, "run", path, "--out", folder, "--threads", str(threads),
                           "--overwrite"],
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    result = {"case": case.name, "setting": setting, "steps": steps,
              "dt": case.duration / steps, "wall": wall, "cpu": cpu, "status": "ok"}
    if done.returncode == 3:
        result["status"] = "unstable"
        print(f"  {setting.label}: unstable ({done.stderr.strip().splitlines()[-1]})",
              file=sys.stderr)
        return result
    if done.returncode != 0:
        sys.exit(f"accuracy_cost: mcdem run {path} exited {done.returncode}:\n{done.stderr}")
    probes = read_csv_columns(os.path.join(folder, "probes.csv"))
    top0 = probes["wall.top.z"][0]
    result["displacement"] = top0 - probes["wall.top.z"]
    result["force"] = probes["wall.top.fz"]
    if "mc.sweeps" in probes:
        result["sweeps"] = int(probes["mc.sweeps"].max())
        result["residual"] = float(probes["mc.residual"].max())
        result["gap_exceeded"] = int(probes["mc.gap_exceeded_steps"].sum())
    result["contacts"] = contacts_at_end(os.path.join(folder, "frames.h5"))
    return result


def contacts_at_end(path):
    """Grain pairs carrying force in the last frame: {(tag_a, tag_b): |F_n|}."""
    import h5py
    with h5py.File(path, "r") as f:
        last = len(f["step"]) - 1
        start = int(f["contacts/frame_start"][last])
        end = start + int(f["contacts/frame_count"][last])
        pairs = f["contacts/pair"][start:end]
        force = np.linalg.norm(f["contacts/normal_force"][start:end], axis=1)
    keep = force > 0
    return dict(zip(map(tuple, pairs[keep].tolist()), force[keep]))


def errors(run, reference):
    """Relative errors of a run against the reference: peak plate force, force-displacement
    curve, contact forces matched by pair, and the KS distance between the P(f/<f>)."""
    peak = abs(run["force"].max() - reference["force"].max()) / abs(reference["force"].max())
    d_ref, f_ref = reference["displacement"], reference["force"]
    # Both runs end at the same largest displacement, so interpolation never extrapolates.
    f_run = np.interp(d_ref, run["displacement"], run["force"])
    curve = np.linalg.norm(f_run - f_ref) / np.linalg.norm(f_ref)
    pairs = sorted(set(run["contacts"]) | set(reference["contacts"]))
    a = np.array([run["contacts"].get(p, 0.0) for p in pairs])
    b = np.array([reference["contacts"].get(p, 0.0) for p in pairs])
    matched = np.linalg.norm(a - b) / np.linalg.norm(b)
    x = np.sort(np.array(list(run["contacts"].values())))
    y = np.sort(np.array(list(reference["contacts"].values())))
    x, y = x / x.mean(), y / y.mean()
    grid = np.concatenate([x, y])
    ks = np.max(np.abs(np.searchsorted(x, grid, side="right") / len(x)
                       - np.searchsorted(y, grid, side="right") / len(y)))
    return {"peak": peak, "curve": curve, "contacts": matched, "ks": float(ks)}


def rounding_floor(case_results):
    """The errors between runs that differ only in the order of their sums: the base run of the
    skin family against each skin variant (a rebuild reorders the grains, and the skin decides
    when rebuilds happen). A dense packing is chaotic, so this, not zero, is the smallest error
    any setting can be shown to have. (lowest, highest) per measure, or None."""
    skins = [r for r in case_results if r["setting"].family == "skin" and r["status"] == "ok"]
    if not skins:
        return None
    base = next(r for r in case_results if r["status"] == "ok" and r["setting"].coupling ==
                "lagged" and r["setting"].family == "dt, lagged" and math.isclose(
                    r["setting"].fraction, skins[0]["setting"].fraction))
    pairs = [errors(r, base) for r in skins]
    return {m: (min(p[m] for p in pairs), max(p[m] for p in pairs)) for m, _ in MEASURES}


MEASURES = [("peak", "peak plate force"), ("curve", "force curve, relative L2"),
            ("contacts", "contact forces by pair, relative L2"),
            ("ks", "KS distance of P(f/<f>)")]


# ---------------------------------------------------------------------------------------------
# The study's record, its table and its figure


def coupling_text(setting):
    if setting.coupling == "classical":
        return "classical model"
    mixed = ", mixed sums" if setting.precision == "mixed" else ""
    if setting.coupling == "lagged":
        return "lagged" + mixed
    if setting.tolerance < 1e-10:
        return f"iterated, {setting.max_sweeps} sweeps"
    text = f"iterated to {setting.tolerance:g}"
    if setting.relaxation is not None:
        text += f", relaxation {setting.relaxation:g}"
    return text + mixed


def record(case, case_results):
    """What the table and the figure need of a case, free of the runs' curves and contacts."""
    runs = []
    for r in case_results:
        s = r["setting"]
        runs.append({
            "label": s.label, "family": s.family, "fraction": r["dt"] / case.safe_dt,
            "dt": r["dt"], "steps": r["steps"], "coupling": coupling_text(s),
            "skin": "default (0.1 r̄)" if s.skin is None else f"{s.skin:g} r̄",
            "gap": "growing" if s.gap is None else f"{s.gap:g} r̄ fixed",
            "sweeps": r.get("sweeps"), "residual": r.get("residual"),
            "gap_exceeded": r.get("gap_exceeded"), "wall": r["wall"], "cpu": r["cpu"],
            "status": r["status"], "errors": r.get("errors")})
    twice = [r for r in case_results if r["status"] == "ok" and r["setting"].family ==
             "dt, iterated 1e-8" and math.isclose(r["setting"].fraction,
                                                   2 * case.reference.fraction)]
    return {"name": case.name, "title": case.title, "safe_dt": case.safe_dt, "runs": runs,
            "floor": rounding_floor(case_results),
            "reference_check": twice[0]["errors"] if twice else None}


def pareto(points):
    """Indices of the points no other point beats in both time and error, by increasing time."""
    order = sorted(range(len(points)), key=lambda k: (points[k][0], points[k][1]))
    front, best = [], math.inf
    for k in order:
        if points[k][1] < best:
            front.append(k)
            best = points[k][1]
    return front


def front_of(case, measure):
    """Labels on the Pareto front of one error measure (the reference and its rerun left out:
    they define the errors)."""
    runs = [r for r in case["runs"] if r["errors"] and r["family"] != "reference" and on_front(r)]
    return {runs[k]["label"] for k in pareto([(r["wall"], r["errors"][measure]) for r in runs])}


def cell(value):
    return "–" if value is None else f"{value:.2g}"


def reference_wall(case):
    return next(r["wall"] for r in case["runs"] if r["label"] == "reference")


def case_table(case):
    front = front_of(case, "curve")
    lines = [f"**{case['title']}**; safe time step {case['safe_dt']:.4g} s. Errors relative to "
             "the reference; in bold the Pareto front of the curve error.", "",
             "| setting | dt / safe bound | coupling | skin, gap | wall [s] | speed-up | peak "
             "| curve L2 | contacts L2 | KS |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in case["runs"]:
        label = f"**{r['label']}**" if r["label"] in front else r["label"]
        knobs = ", ".join(k for k in (r["skin"] if "default" not in r["skin"] else "",
                                      r["gap"] if r["gap"] != "growing" else "") if k) or "–"
        errs = ([cell(r["errors"][m]) for m, _ in MEASURES] if r["errors"]
                else [r["status"]] * len(MEASURES))
        lines.append(f"| {label} | {r['fraction']:.3g} | {r['coupling']} | {knobs} | "
                     f"{r['wall']:.1f} | {reference_wall(case) / r['wall']:.0f} | "
                     + " | ".join(errs) + " |")
    if case["floor"]:
        lines.append("| *rounding floor: skin variants against each other* | | | | | | "
                     + " | ".join(f"{cell(lo)}–{cell(hi)}" for lo, hi in
                                  (case["floor"][m] for m, _ in MEASURES)) + " |")
    if case["reference_check"]:
        lines.append("| *reference against itself at twice its dt* | | | | | | "
                     + " | ".join(cell(case["reference_check"][m]) for m, _ in MEASURES) + " |")
    return "\n".join(lines)


SUMMARY = ["reference", "case file: dt 1e-05 s lagged", "dt 1/16 lagged", "dt 1/4 lagged",
           "dt 1/2 lagged", "dt 1 lagged", "dt 1/16 lagged mixed", "dt 1/4 lagged mixed",
           "dt 1 lagged mixed", "dt 1/8 iterated 1e-8", "dt 1/8 iterated 1e-4",
           "dt 1/4 iterated 1e-4", "dt 1 iterated 1e-4", "dt 1/4 iterated 1e-06", "dt 1 2 sweeps",
           "dt 1/4 gap 0.01", "dt 1 classical"]


def summary_table(study):
    """The rows that carry the conclusions, both cases side by side."""
    cases = study["cases"]
    head = "| setting | " + " | ".join(
        f"{c['name']}: wall [s] | peak | curve | contacts | KS" for c in cases) + " |"
    lines = [head, "|---|" + "---|" * (5 * len(cases))]
    for label in SUMMARY:
        cells = []
        for c in cases:
            r = next((r for r in c["runs"] if r["label"] == label), None)
            if r is None:
                cells += ["–"] * 5
            elif not r["errors"]:
                cells += [f"{r['wall']:.1f}"] + [r["status"]] * 4
            else:
                cells += [f"{r['wall']:.1f}"] + [cell(r["errors"][m]) for m, _ in MEASURES]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    if all(c["floor"] for c in cases):
        lines.append("| *rounding floor* | " + " | ".join(
            " | ".join([""] + [f"{cell(lo)}–{cell(hi)}" for lo, hi in
                               (c["floor"][m] for m, _ in MEASURES)]) for c in cases) + " |")
    return "\n".join(lines)


def write_outputs(study, out):
    with open(os.path.join(out, "accuracy_cost.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "setting", "family", "dt_over_safe", "dt_s", "steps", "coupling",
                    "skin", "gap", "most_sweeps", "largest_residual", "gap_exceeded_steps",
                    "wall_s", "cpu_s", "status"] + [f"error_{m}" for m, _ in MEASURES])
        for c in study["cases"]:
            for r in c["runs"]:
                w.writerow([c["name"], r["label"], r["family"], f"{r['fraction']:.6g}",
                            f"{r['dt']:.6g}", r["steps"], r["coupling"], r["skin"], r["gap"],
                            r["sweeps"] if r["sweeps"] is not None else "",
                            f"{r['residual']:.3g}" if r["residual"] is not None else "",
                            r["gap_exceeded"] if r["gap_exceeded"] is not None else "",
                            f"{r['wall']:.3f}", f"{r['cpu']:.3f}", r["status"]]
                           + ([f"{r['errors'][m]:.6g}" for m, _ in MEASURES] if r["errors"]
                              else [""] * len(MEASURES)))
    text = ["# What accuracy costs: the table of `bench/accuracy_cost/accuracy_cost.py`", "",
            "Errors: peak plate force (relative), force-displacement curve (relative L2 on the "
            "reference's displacement samples), contact normal forces at the largest compression "
            "matched by grain pair (relative L2), Kolmogorov–Smirnov distance between the "
            "distributions of f/<f>. Speed-up: the reference's wall time over the run's.", "",
            summary_table(study), ""]
    for c in study["cases"]:
        text += [case_table(c), ""]
    text.append(study["context"])
    ratios = sorted(r["wall"] / r["cpu"] for c in study["cases"] for r in c["runs"] if r["cpu"])
    if ratios:
        text.append(f"\nWall time over CPU time: median {ratios[len(ratios) // 2]:.2f}, from "
                    f"{ratios[0]:.2f} to {ratios[-1]:.2f} (about 1 where mcdem had a core to "
                    f"itself).")
    open(os.path.join(out, "accuracy_cost.md"), "w").write("\n".join(text) + "\n")
    plot(study, os.path.join(out, "accuracy_cost.png"))


FAMILY_STYLE = {
    "dt, lagged": ("tab:blue", "o"), "the case file's setting": ("tab:cyan", "h"),
    "dt, lagged, mixed": ("navy", "p"), "dt, iterated 1e-4, mixed": ("darkred", "8"),
    "dt, iterated 1e-8": ("tab:red", "s"), "dt, iterated 1e-4": ("tab:orange", "D"),
    "tolerance": ("gold", "d"), "2 sweeps": ("tab:brown", "v"), "relaxation": ("tab:pink", "P"),
    "skin": ("tab:green", "^"), "gap (fixed)": ("tab:purple", "X"),
    "classical model": ("tab:gray", "*"), "reference": ("black", "o"),
}


def short_label(label):
    """A label short enough to print beside a point in the figure."""
    if label.startswith("case file"):
        return "case file"
    for long, short in (("dt ", ""), (" lagged", " lag"), ("iterated ", "it "),
                        (" 2 sweeps", " 2 sweeps"), ("relax ", "ω "), ("classical", "classical")):
        label = label.replace(long, short)
    return label


def on_front(run):
    """The classical model is another model, not a cheaper setting of this one: it is drawn but
    kept off the front."""
    return run["family"] != "classical model"


def plot(study, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cases = study["cases"]
    fig, axes = plt.subplots(len(cases), len(MEASURES), squeeze=False,
                             figsize=(4.8 * len(MEASURES), 4.5 * len(cases) + 0.8))
    for row, case in enumerate(cases):
        runs = [r for r in case["runs"] if r["errors"] and r["family"] != "reference"]
        for col, (measure, title) in enumerate(MEASURES):
            ax = axes[row][col]
            t = np.array([r["wall"] for r in runs])
            # An error of exactly zero has no place on a log axis; none occurs off the reference.
            e = np.maximum([r["errors"][measure] for r in runs], 1e-15)
            for family in FAMILY_STYLE:
                pick = [k for k, r in enumerate(runs) if r["family"] == family]
                if pick:
                    colour, marker = FAMILY_STYLE[family]
                    ax.loglog(t[pick], e[pick], marker, color=colour, markersize=6, alpha=0.85,
                              linestyle="none", label=family)
            eligible = [k for k, r in enumerate(runs) if on_front(r)]
            front = [eligible[k] for k in pareto([(t[k], e[k]) for k in eligible])]
            # Drawn as a staircase: no setting lies below and to the left of it.
            ax.step(t[front], e[front], where="post", color="k", linewidth=1.0, alpha=0.7,
                    label="Pareto front (multiple-contact settings)")
            ax.loglog(t[front], e[front], "o", markerfacecolor="none", markeredgecolor="k",
                      markersize=11, linestyle="none")
            labelled = []
            for k in front:
                # Points of the front that nearly coincide get one label between them.
                x, y = math.log10(t[k]), math.log10(e[k])
                if any(abs(x - u) < 0.2 and abs(y - v) < 0.35 for u, v in labelled):
                    continue
                labelled.append((x, y))
                ax.annotate(short_label(runs[k]["label"]), (t[k], e[k]), fontsize=6.5,
                            xytext=(6, -10 if len(labelled) % 2 else 4),
                            textcoords="offset points")
            ax.axvline(reference_wall(case), color="k", linestyle=":", linewidth=1,
                       label="the reference's wall time")
            if case["reference_check"]:
                ax.axhline(case["reference_check"][measure], color="0.4", linestyle="--",
                           linewidth=1, label="the reference against itself at twice its dt")
            if case["floor"]:
                ax.text(0.98, 0.02, f"rounding floor {case['floor'][measure][1]:.0e}",
                        transform=ax.transAxes, ha="right", va="bottom", fontsize=7,
                        color="0.35")
            ax.set_title(f"{case['name']}: {title}", fontsize=10)
            ax.set_xlabel("wall time [s], one thread")
            ax.set_ylabel("error against the reference" if col == 0 else "")
            ax.grid(alpha=0.3, which="both")
    handles, labels = [], []
    for ax in axes.flat:
        for h, label in zip(*ax.get_legend_handles_labels()):
            if label not in labels:
                handles.append(h)
                labels.append(label)
    fig.legend(handles, labels, loc="lower center", ncol=6, fontsize=8, frameon=False)
    fig.suptitle("What accuracy costs. " + "; ".join(c["title"] for c in cases)
                 + ". Labels: dt as a fraction of the safe bound, coupling.", fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 0.97))
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------


def check_quick(study):
    """The quick mode's assertions; each fails when the pipeline is wrong."""
    failures = []
    for case in study["cases"]:
        runs = {r["label"]: r for r in case["runs"]}
        for r in case["runs"]:
            if r["status"] != "ok":
                failures.append(f"{case['name']}: {r['label']} did not finish ({r['status']})")
                continue
            for m, value in r["errors"].items():
                if not math.isfinite(value):
                    failures.append(f"{case['name']}: {r['label']}: the {m} error is {value}")
        # The same scene twice gives the same bits, so any error here is the pipeline's.
        rerun = runs["reference rerun"]["errors"] or {}
        if not rerun or any(v != 0 for v in rerun.values()):
            failures.append(f"{case['name']}: the reference against its rerun is {rerun}, not 0")
        # Four times the time step on the same coupling must show: the time-step error is above
        # the rounding floor of these short runs.
        fine, coarse = runs["dt 1/4 lagged"]["errors"], runs["dt 1 lagged"]["errors"]
        if fine and coarse and not fine["curve"] < 0.5 * coarse["curve"]:
            failures.append(f"{case['name']}: dt 1/4 (curve error {fine['curve']:.3g}) is not "
                            f"twice as accurate as dt 1 ({coarse['curve']:.3g})")
        # Mixed sums round at 1e-6 of the induced overlaps, far below the time-step error: at the
        # same dt the errors agree to a hundredth of themselves.
        mixed = runs["dt 1/4 lagged mixed"]["errors"]
        if mixed and fine and any(abs(mixed[m] - fine[m]) > 1e-2 * fine[m] + 1e-9
                                  for m in ("peak", "curve", "contacts")):
            failures.append(f"{case['name']}: mixed sums ({mixed}) are not as accurate as double "
                            f"({fine}) at dt 1/4")
        # The model error dwarfs the numerical one: a classical run must be far off.
        model, same = runs["dt 1/4 classical"]["errors"], runs["dt 1/4 lagged"]["errors"]
        if model and same and not model["peak"] > 10 * same["peak"]:
            failures.append(f"{case['name']}: the classical model (peak error "
                            f"{model['peak']:.3g}) is not far from the reference")
    for name in ("accuracy_cost.csv", "accuracy_cost.md", "accuracy_cost.png"):
        path = os.path.join(study["out"], name)
        if not os.path.isfile(path) or os.path.getsize(path) == 0:
            failures.append(f"{path} was not written")
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="tiny sizes, a smoke test")
    parser.add_argument("--out", help="default bench/accuracy_cost/results, with --quick "
                                      "out/accuracy_cost-quick")
    parser.add_argument("--runs", help="folder for the runs (default: out/accuracy_cost/runs, "
                                       "with --quick out/accuracy_cost-quick/runs)")
    parser.add_argument("--mcdem", default=os.path.join(ROOT, "build", "mcdem"))
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--cases", default="hydrogel,packing")
    parser.add_argument("--replot", action="store_true",
                        help="redraw the table and figure from RUNS/study.json, run nothing")
    args = parser.parse_args()
    tag = "accuracy_cost-quick" if args.quick else "accuracy_cost"
    out = args.out or (os.path.join(ROOT, "out", tag) if args.quick
                       else os.path.join(HERE, "results"))
    runs_dir = args.runs or os.path.join(ROOT, "out", tag, "runs")
    os.makedirs(out, exist_ok=True)
    os.makedirs(runs_dir, exist_ok=True)
    saved = os.path.join(runs_dir, "study.json")
    if args.replot:
        study = json.load(open(saved))
        study["out"] = out
        write_outputs(study, out)
        return

    started = time.perf_counter()
    load_before = os.getloadavg()[0]
    cases = []
    for name in args.cases.split(","):
        if name == "hydrogel":
            case = hydrogel_case(args.quick)
        elif name == "packing":
            case = packing_case(args.mcdem, runs_dir, args.quick, args.threads)
        else:
            sys.exit(f"accuracy_cost: no case {name!r}")
        resolve(args.mcdem, case, os.path.join(runs_dir, name))
        cases.append(case)

    records = []
    for case in cases:
        print(f"{case.name}: {case.title}; safe dt {case.safe_dt:.4g} s", file=sys.stderr)
        case_results = []
        for setting in [case.reference] + case.grid:
            r = run_setting(args.mcdem, case, setting, runs_dir, args.threads)
            case_results.append(r)
            print(f"  {setting.label}: {r['steps']} steps, {r['wall']:.1f} s "
                  f"(elapsed {time.perf_counter() - started:.0f} s)", file=sys.stderr)
        for r in case_results:
            if r["status"] == "ok":
                r["errors"] = errors(r, case_results[0])
        records.append(record(case, case_results))

    total = time.perf_counter() - started
    notes = []
    for c in records:
        if c["reference_check"]:
            e = c["reference_check"]
            notes.append(f"{c['name']}: the reference against the same coupling at twice its dt "
                         f"(which bounds the reference's own error where errors shrink with dt): peak {e['peak']:.2g}, "
                         f"curve {e['curve']:.2g}, contacts {e['contacts']:.2g}, KS "
                         f"{e['ks']:.2g}.")
    command = " ".join(["bench/accuracy_cost/accuracy_cost.py"] + sys.argv[1:])
    study = {"cases": records, "out": out, "total_s": total, "command": command,
             "context": "\n\n".join(notes + [
                 f"`{command}`, `--threads {args.threads}`: the whole study took {total:.0f} s "
                 f"(load average {load_before:.1f} at the start, {os.getloadavg()[0]:.1f} at the "
                 f"end; CPU times are in accuracy_cost.csv)."])}
    json.dump(study, open(saved, "w"), indent=1)
    write_outputs(study, out)
    print(open(os.path.join(out, "accuracy_cost.md")).read())
    if args.quick:
        failures = check_quick(study)
        for f in failures:
            print(f"accuracy_cost --quick: FAILED: {f}", file=sys.stderr)
        if failures:
            sys.exit(1)
        print(f"accuracy_cost --quick: all checks passed in {total:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
