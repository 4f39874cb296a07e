#!/usr/bin/env python3
"""Replicates the BPM calibration runs of Quist (2012), Tables 4 and 5, with `bpmcal spb`.

Table 4 (BPM_fine, section 5.2.1): nine strength settings on a ~23 mm rock; the thesis states
that 13.29 MPa corresponds to ~8000 N and that runs 5 and 6 come close. Table 5 (BPM_coarse,
5.2.2): twenty settings C1-C20 on a bonded cylinder; ~13.3 MPa corresponds to ~95,000 N, met
by C15 (the crusher's setting, Table 6). Each run's stated values come from the tables; the
unstated ones live in data/spb-examples/thesis_table{4,5}.toml, each with its source, and are
discussed in docs/validation.md ("Against the thesis").

    scripts/replicate_thesis.py --bpmcal build/bpmcal --out out/thesis
    scripts/replicate_thesis.py --runs 5,6,C15 --extra "--bond-radius-multiplier 2 --bond-radius-above-spheres" \
        --out out/thesis-rb2      # one assumption varied, on a subset of runs

    scripts/replicate_thesis.py --runs table4 --rock cylinder:23.2,23.2,0.73 --out out/t4-cyl
                              # the fine bed in a flat-ended cylinder instead of the rock
    scripts/replicate_thesis.py --self-test   # the analysis on hand-computed cases

Prints the table beside the thesis's statements and writes it to OUT/table.md; every run's
`bpmcal spb` output stays in OUT/<run>/, with a twin stopped at its 50 N height in OUT/<run>-t0/
(its VTK files give the frame of the break positions). Beside the forces: the order of the runs
read raw and after one common factor, and per run the bonds broken by the peak (in tension, within
one and two mean sphere diameters of a plate against the body's share there), the load drops of
more than 10 / 20 / 35 % of the peak, and the bonds that broke in each drop above 20 %.
Refuses an existing OUT unless --force.
"""
import argparse
import bisect
import json
import math
import os
import shlex
import shutil
import subprocess
import sys
import time

THESIS_F4_N = 8000.0    # 5.2.1: "the critical force that corresponds to 13.29 MPa is approximately 8000 N"
THESIS_F5_N = 95000.0   # 5.2.2: "the critical force corresponding to ~ 13.3 MPa is around 95'000 N"

# Table 4: run, kn (GN/m3), ks (GN/m3), sigma_c (MPa), tau_c (MPa)
TABLE4 = [(str(i + 1), 2500.0, 1000.0, s, t)
          for i, (s, t) in enumerate((s, t) for s in (10.0, 45.0, 80.0) for t in (5.0, 12.5, 20.0))]
# Table 5
TABLE5 = [("C1", 1670, 667, 45, 16), ("C2", 1670, 667, 45, 12), ("C3", 1670, 667, 45, 8),
          ("C4", 1670, 667, 45, 4), ("C5", 1670, 667, 45, 2), ("C6", 1670, 667, 45, 1),
          ("C7", 2004, 800.4, 45, 16), ("C8", 2004, 800.4, 45, 12), ("C9", 2004, 800.4, 45, 8),
          ("C10", 2004, 800.4, 45, 4), ("C11", 2004, 800.4, 45, 2), ("C12", 2004, 800.4, 45, 1),
          ("C13", 1670, 667, 30, 30), ("C14", 1670, 667, 33, 27), ("C15", 1670, 667, 36, 24),
          ("C16", 1670, 667, 39, 21), ("C17", 1670, 667, 42, 18), ("C18", 1670, 667, 45, 15),
          ("C19", 1670, 667, 48, 12), ("C20", 1670, 667, 51, 9)]


def fail(msg):
    print("replicate_thesis: " + msg, file=sys.stderr)
    sys.exit(2)


def hiramatsu_oka_d(force_n, strength_pa):
    """Eq. 19 solved for D (m): the loading-point distance a force and a strength imply."""
    return math.sqrt(2.8 * force_n / (math.pi * strength_pa))


def peak_compression(out_dir, test):
    """Plate travel at the peak force / height (-), from the test's record (records/<id>.csv)."""
    best_f, best_d = -1.0, 0.0
    with open(os.path.join(out_dir, "records", test["id"] + ".csv"), encoding="utf-8") as f:
        header = f.readline().strip().split(",")
        di, fi = header.index("displacement_mm"), header.index("force_N")
        for line in f:
            cells = line.split(",")
            if float(cells[fi]) > best_f:
                best_f, best_d = float(cells[fi]), float(cells[di])
    return best_d / test["height_mm"]


def read_vtk_polydata(path):
    """POINTS (m), LINES (index pairs) and the named scalars of a bpmcal legacy-VTK file
    (calibration/protocols/paraview_output.hpp: "SCALARS name type 1 / LOOKUP_TABLE default")."""
    with open(path, encoding="utf-8") as f:
        words = f.read().split()
    i = words.index("POINTS")
    n = int(words[i + 1])
    vals = [float(w) for w in words[i + 3:i + 3 + 3 * n]]
    points = [tuple(vals[3 * k:3 * k + 3]) for k in range(n)]
    lines = []
    if "LINES" in words:
        j = words.index("LINES")
        lines = [(int(words[j + 4 + 3 * k]), int(words[j + 5 + 3 * k])) for k in range(int(words[j + 1]))]
    scalars = {}
    for j, w in enumerate(words):
        if w == "SCALARS":
            count = len(points) if "POINT_DATA" in words[:j] and "CELL_DATA" not in words[:j] else len(lines)
            scalars[words[j + 1]] = [float(x) for x in words[j + 6:j + 6 + count]]
    return points, lines, scalars


def read_geometry(out_dir, test_id):
    """The test's rock at its 50 N height (thesis 5.1): bottom plate, plate gap, mean sphere
    diameter and every bond's centre (m).

    From a twin run stopped at once (--compression 0.001 --vtk): the same test up to the 50 N
    height, so its final state is this test's state there (plate travel so far: a few micrometres
    on most rocks, up to 0.75 mm where a loose tip gives way first). bpmcal writes break positions
    in the World's frame (the rock centred on its spheres' mean, the bottom plate at min z - r),
    which only the VTK files show."""
    base = os.path.join(out_dir, "virtual", test_id)
    xs, _, scalars = read_vtk_polydata(base + "_spheres.vtk")
    radii = scalars["radius_m"]
    zlo = min(x[2] - r for x, r in zip(xs, radii))
    zhi = max(x[2] + r for x, r in zip(xs, radii))
    _, lines, _ = read_vtk_polydata(base + "_bonds.vtk")
    centres = []
    for i, j in lines:
        # bond centre as the engine records it (engine/parallel_bond.cpp, record_break): the middle
        # of the gap between the two sphere surfaces along the centre line
        d = math.dist(xs[i], xs[j])
        li = radii[i] + 0.5 * (d - radii[i] - radii[j])
        centres.append(tuple(xs[i][c] + li / d * (xs[j][c] - xs[i][c]) for c in range(3)))
    return {"zlo": zlo, "gap0": zhi - zlo, "d_sphere": 2.0 * sum(radii) / len(radii), "bond_z": [c[2] for c in centres]}


def breakage_events(force, threshold):
    """Load drops: peak-to-valley swings of the force larger than `threshold` (N), found with
    hysteresis so that noise below the threshold makes no event; returns (peak index, valley
    index) for each, in order."""
    events, hi, lo, falling = [], 0, 0, False
    for k, f in enumerate(force):
        if not falling:
            if f > force[hi]:
                hi = k
            elif force[hi] - f > threshold:
                falling, lo = True, k
        else:
            if f < force[lo]:
                lo = k
            elif f - force[lo] > threshold:
                events.append((hi, lo))
                falling, hi = False, k
    if falling:
        events.append((hi, lo))
    return events


def read_record(out_dir, test_id):
    """time (s), plate travel (m), force (N) of one test's record."""
    t, d, f = [], [], []
    with open(os.path.join(out_dir, "records", test_id + ".csv"), encoding="utf-8") as fh:
        header = fh.readline().strip().split(",")
        ti, di, fi = header.index("time_s"), header.index("displacement_mm"), header.index("force_N")
        for line in fh:
            c = line.split(",")
            t.append(float(c[ti]))
            d.append(1e-3 * float(c[di]))
            f.append(float(c[fi]))
    return t, d, f


def break_analysis(out_dir, test, geom):
    """Bond breaks up to the peak force: tension/shear shares, and the share whose centre lay
    within one and two mean sphere diameters of a plate when it broke (thesis 5.2.2: "the bonds in
    contact with the compression plates could not withstand the local stress"), beside the share
    of the body's bonds within the same distances at the start; load drops over the whole record.

    Zones of 1 and 2 diameters: a rock's tips are coarse spheres, whose bond centres lie 1.2-1.4
    mean diameters from the plate it rests on (rock26mm: none of its 2,907 bonds within one)."""
    t, d, f = read_record(out_dir, test["id"])
    k_peak = max(range(len(f)), key=lambda k: f[k])
    with open(os.path.join(out_dir, "virtual", test["id"] + ".json"), encoding="utf-8") as fh:
        v = json.load(fh)["broken_bonds_over_time"]
    zlo, dia = geom["zlo"], geom["d_sphere"]
    # depth below the nearer plate, in mean sphere diameters; the top plate where it stood then
    # (the record's travel counts from the initial gap, the twin's state is at the 50 N height)
    depth = lambda z, top: min(z - zlo, top - z) / dia
    top_at = lambda tb: zlo + 1e-3 * test["gap0_mm"] - d[min(bisect.bisect_left(t, tb), len(d) - 1)]
    every = [(tb, m, depth(1e-3 * p[2], top_at(tb))) for tb, m, p in zip(v["time_s"], v["mode"], v["position_mm"])]
    at_peak = [(m, x) for tb, m, x in every if tb <= t[k_peak]]
    body = [depth(z, zlo + geom["gap0"]) for z in geom["bond_z"]]
    # each drop of more than 20 % of the peak: its force, compression, and the bonds that broke
    # from its start to its valley, with the share within one and two diameters of a plate
    drops = []
    for hi, lo in breakage_events(f, 0.2 * f[k_peak]):
        during = [x for tb, _, x in every if t[hi] - 1e-12 <= tb <= t[lo]]
        drops.append({"force_n": f[hi], "compression": d[hi] / (1e-3 * test["height_mm"]), "broken": len(during),
                      "near": [sum(1 for x in during if x < n) for n in (1, 2)]})
    return {
        "broken_at_peak": len(at_peak),
        "tension_at_peak": sum(1 for m, _ in at_peak if m == "tension"),
        "tension_all": sum(1 for m in v["mode"] if m == "tension"), "broken_all": len(v["mode"]),
        "near_at_peak": [sum(1 for _, x in at_peak if x < n) for n in (1, 2)],
        "body_near_share": [sum(1 for x in body if x < n) / len(body) for n in (1, 2)],
        "zone_mm": 1e3 * dia,
        "events": {str(p): len(breakage_events(f, p / 100.0 * f[k_peak])) for p in (10, 20, 35)},
        "drops_20": drops,
    }


def run_bpmcal(cmd, name):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"run {name} failed ({' '.join(shlex.quote(c) for c in cmd)}):\n{p.stderr.strip()}")


def twin_command(cmd, out_dir):
    """The same test stopped at once (0.001 % compression) with its VTK files: its final state
    is the bonded rock at the start."""
    twin, k = [], 0
    while k < len(cmd):
        if cmd[k] in ("--out", "--compression"):
            k += 2
            continue
        twin.append(cmd[k])
        k += 1
    return twin + ["--out", out_dir, "--compression", "0.001", "--vtk"]


def run_one(args, run, table, out_dir):
    name, kn, ks, sc, tc = run
    cmd = [args.bpmcal, "spb", "--kn", f"{kn}e9", "--ks", f"{ks}e9", "--sigma-c", f"{sc}e6",
           "--tau-c", f"{tc}e6", "--threads", str(args.threads), "--quiet", "--out", out_dir]
    if table == 4:
        cmd += ["--params", os.path.join(args.data, "thesis_table4.toml")]
        if args.rock.startswith("cylinder:"):
            # the fine bed in a flat-ended cylinder: the same bonds, contacts and bed, another way in
            # for the load (docs/notes/2026-12-25-thesis-replication-3.md)
            d, h, u = args.rock[len("cylinder:"):].split(",")
            cmd += ["--cylinder", f"{d},{h}", "--cylinder-unit", u]
        else:
            cmd += ["--cluster", args.rock]
        if args.tests4:
            cmd += ["--tests", str(args.tests4)]
    else:
        cmd += ["--params", os.path.join(args.data, "thesis_table5.toml"), "--cylinder", args.cylinder,
                "--cylinder-unit", args.cylinder_unit]
    cmd += shlex.split(args.extra)
    reused = os.path.join(args.reuse, os.path.basename(out_dir)) if args.reuse else ""
    t0 = time.monotonic()
    if reused:
        # Tabulate an earlier replication's output again (same options assumed): copied, not rerun.
        if not os.path.isfile(os.path.join(reused, "summary.json")):
            fail(f"--reuse: {reused}/summary.json: expected the output of run {name}")
        shutil.copytree(reused, out_dir)
    else:
        run_bpmcal(cmd, name)
    wall = float("nan") if reused else time.monotonic() - t0
    # The twin stopped at once: the bonded rock's geometry (read_geometry). Cheap (< 1 s).
    if reused and os.path.isdir(os.path.join(reused + "-t0", "virtual")):
        shutil.copytree(reused + "-t0", out_dir + "-t0")
    else:
        run_bpmcal(twin_command(cmd, out_dir + "-t0"), name + " (geometry twin)")
    with open(os.path.join(out_dir, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    tests = summary["tests"]
    # The thesis's critical force is "the peak force at which breakage occurs" (5.1): the peak of
    # the curve up to breakage. bpmcal's detected critical force (the force before the main drop,
    # labdata's detector) is printed beside it; in sequential breakage it can lie well below the
    # peak. An unbroken test (10 % compression reached) counts with its peak, a lower bound of
    # its critical force: the run's mean is then a lower bound too (marked ">=").
    forces = [t["peak_force_N"] for t in tests]
    detected = [t["critical_force_N"] for t in tests if t["broken"]]
    comp = [peak_compression(out_dir, t) for t in tests if t["broken"]]
    modes = sorted({t["mode"] for t in tests})
    breaks = [break_analysis(out_dir, t, read_geometry(out_dir + "-t0", t["id"])) for t in tests]
    return {
        "run": name, "kn": kn, "ks": ks, "sigma_c": sc, "tau_c": tc, "wall_s": wall,
        "tests": len(tests), "broken": sum(1 for t in tests if t["broken"]),
        "fc_n": sum(forces) / len(forces),
        "detected_n": sum(detected) / len(detected) if detected else float("nan"),
        "fc_each": [t["critical_force_N"] for t in tests],
        "height_mm": sum(t["height_mm"] for t in tests) / len(tests),
        "compression": sorted(comp)[len(comp) // 2] if comp else float("nan"),
        "modes": "/".join(modes), "spheres": tests[0]["spheres"], "bonds": tests[0]["bonds"],
        "dt_s": tests[0]["dt_s"], "bond_radius": summary["configuration"]["bond_radius"],
        "breaks": breaks, "largest_fragment": [t["largest_fragment_mass_fraction"] for t in tests],
    }


def fmt_row(r, target):
    ratio = r["fc_n"] / target
    lb = ">=" if r["broken"] < r["tests"] else ""
    comp = f"{100 * r['compression']:.2f}" if r["broken"] else "-"
    return (f"| {r['run']:>3} | {r['kn']:g} | {r['ks']:g} | {r['sigma_c']:g} | {r['tau_c']:g} | "
            f"{lb}{r['fc_n'] / 1e3:.2f} | {lb}{ratio:.2f} | {r['detected_n'] / 1e3:.2f} | {comp} | {r['modes']} | "
            f"{r['broken']}/{r['tests']} | {r['wall_s']:.0f} |")


BREAKS_HEAD = ("| run | broken bonds at peak | in tension at peak % | in tension at end % | broken at peak within "
               "1 / 2 sphere diameters of a plate % | body's bonds within 1 / 2 diameters % | load drops "
               "> 10 / 20 / 35 % of peak | largest fragment at end |\n|---|---|---|---|---|---|---|---|")


def fmt_breaks_row(r):
    """Sums over the run's tests (one, unless --tests4); load drops and fragments per test."""
    b = r["breaks"]
    at_peak = sum(x["broken_at_peak"] for x in b)
    pct = lambda num, den: f"{100.0 * num / den:.0f}" if den else "-"
    near = " / ".join(pct(sum(x["near_at_peak"][n] for x in b), at_peak) for n in (0, 1))
    body = " / ".join(f"{100.0 * sum(x['body_near_share'][n] for x in b) / len(b):.1f}" for n in (0, 1))
    drops = ", ".join("/".join(str(x["events"][k]) for k in ("10", "20", "35")) for x in b)
    return (f"| {r['run']:>3} | {at_peak} | {pct(sum(x['tension_at_peak'] for x in b), at_peak)} | "
            f"{pct(sum(x['tension_all'] for x in b), sum(x['broken_all'] for x in b))} | {near} | {body} | "
            f"{drops} | {', '.join(f'{x:.2f}' for x in r['largest_fragment'])} |")


def drops_text(rows, label):
    """The load drops of more than 20 % of the peak, per run: force, compression, bonds broken in
    the drop and the share of them within 1 / 2 mean sphere diameters of a plate."""
    lines = [f"{label} load drops > 20 % of the peak (force kN @ compression %: bonds broken in the drop, "
             "% within 1 / 2 diameters of a plate):", ""]
    for r in rows:
        for k, b in enumerate(r["breaks"]):
            cells = [f"{e['force_n'] / 1e3:.2f} @ {100 * e['compression']:.1f}: {e['broken']}, "
                     + " / ".join(f"{100.0 * n / e['broken']:.0f}" if e["broken"] else "-" for n in e["near"])
                     for e in b["drops_20"]]
            tag = r["run"] + (f" test {k + 1}" if len(r["breaks"]) > 1 else "")
            lines.append(f"- {tag}: " + ("; ".join(cells) if cells else "none"))
    return lines + [""]


def common_factor_text(rows, pair, label):
    """The thesis's 8 kN read after one common factor on every force (a bed, rock or pose that
    the thesis does not state scales all nine alike): the level that puts both named runs nearest
    is their geometric mean, so they are the two nearest at some level exactly when no other run's
    force lies between theirs. A run within 1 % of one of them (4 and 7, 5 and 8 are the same
    curve when every bond breaks in shear) counts as tied, not nearer."""
    by = {r["run"]: r["fc_n"] for r in rows}
    if not all(n in by for n in pair) or len(rows) <= len(pair):
        return []
    lo, hi = sorted(by[n] for n in pair)
    level = math.sqrt(lo * hi)
    tied = [n for n, f in by.items() if n not in pair and any(abs(f / by[m] - 1) <= 1e-2 for m in pair)]
    nearer = [n for n, f in by.items() if n not in pair and n not in tied and lo < f < hi]
    verdict = ("yes" if not nearer else "no: " + ", ".join(f"{n} ({by[n] / 1e3:.2f} kN)" for n in nearer) +
               " between them") + ("; tied: " + ", ".join(tied) if tied else "")
    return [f"{label}: after one common factor (8 kN put at sqrt(F{pair[0]} F{pair[1]}) = {level / 1e3:.2f} kN, "
            f"factor {THESIS_F4_N / level:.2f}): runs {' and '.join(pair)} the two nearest? {verdict}"]


def order_text(rows, target, stated, label):
    """Ranks the runs by |log(Fc / target)| and compares the closest with the thesis's choice."""
    ranked = sorted(rows, key=lambda r: abs(math.log(r["fc_n"] / target)) if r["fc_n"] > 0 else 1e9)
    by_force = sorted(rows, key=lambda r: r["fc_n"])
    lines = [f"{label}: runs by peak force, low to high: " + " < ".join(
                 r["run"] + ("(>=)" if r["broken"] < r["tests"] else "") for r in by_force),
             f"{label}: closest to {target / 1e3:g} kN: " + ", ".join(
                 f"{r['run']} ({r['fc_n'] / 1e3:.2f} kN)" for r in ranked[:3])]
    present = [s for s in stated if any(r["run"] == s for r in rows)]
    if present and len(rows) > len(present):
        top = {r["run"] for r in ranked[:len(present)]}
        verdict = "agrees" if top == set(present) else "differs"
        lines.append(f"{label}: thesis's choice {', '.join(present)}; the closest {len(present)} here: "
                     f"{', '.join(r['run'] for r in ranked[:len(present)])} ({verdict})")
    if len(rows) > 1:
        f = [r["fc_n"] for r in rows if r["fc_n"] > 0]
        lines.append(f"{label}: spread max/min {max(f) / min(f):.1f}")
    return lines


def self_test():
    """Hand-computed checks of the analysis (no bpmcal run): load drops, the common-factor
    reading, the bond centre and the VTK reader. Exit 0 when all hold."""
    import tempfile
    checks = []
    # a curve with two drops of 60 N and 50 N from 100 N; wiggles of 5 N are noise at 20 N
    f = [0, 50, 100, 95, 100, 40, 45, 60, 80, 90, 40, 38, 0]
    checks.append(("two drops > 20 N", breakage_events(f, 20.0) == [(2, 5), (9, 12)]))
    checks.append(("no drop > 100 N", breakage_events(f, 100.0) == []))
    checks.append(("wiggles of 5 N count at 4 N", breakage_events(f, 4.0) == [(2, 3), (4, 5), (9, 12)]))
    row = lambda n, fc: {"run": n, "fc_n": fc}
    yes = common_factor_text([row("5", 1000), row("6", 2000), row("8", 1005), row("9", 2500)], ["5", "6"], "t")
    no = common_factor_text([row("5", 1000), row("6", 2000), row("3", 1500)], ["5", "6"], "t")
    checks.append(("tie within 1 % is no obstacle", "? yes; tied: 8" in yes[0] and "1.41 kN" in yes[0]))
    checks.append(("a run between the two is", "? no: 3 (1.50 kN) between them" in no[0]))
    with tempfile.TemporaryDirectory() as tmp:
        os.makedirs(os.path.join(tmp, "virtual"))
        # two spheres, radii 1 and 2 mm, centres 4 mm apart on z: gap 1 mm, bond centre at z = 1.5 mm
        with open(os.path.join(tmp, "virtual", "v1_spheres.vtk"), "w", encoding="utf-8") as fh:
            fh.write("# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 2 double\n0 0 0\n0 0 0.004\n"
                     "POINT_DATA 2\nSCALARS radius_m double 1\nLOOKUP_TABLE default\n0.001\n0.002\n")
        with open(os.path.join(tmp, "virtual", "v1_bonds.vtk"), "w", encoding="utf-8") as fh:
            fh.write("# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 2 double\n0 0 0\n0 0 0.004\n"
                     "LINES 1 3\n2 0 1\nCELL_DATA 1\nSCALARS intact int 1\nLOOKUP_TABLE default\n1\n")
        g = read_geometry(tmp, "v1")
    close = lambda a, b: abs(a - b) < 1e-12
    checks.append(("bottom plate at min z - r", close(g["zlo"], -0.001)))
    checks.append(("gap from the envelope", close(g["gap0"], 0.007)))
    checks.append(("mean diameter", close(g["d_sphere"], 0.003)))
    checks.append(("bond centre mid-gap", len(g["bond_z"]) == 1 and close(g["bond_z"][0], 0.0015)))
    for name, ok in checks:
        print(("ok   " if ok else "FAIL ") + name)
    return 0 if all(ok for _, ok in checks) else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bpmcal", default="build/bpmcal", help="the bpmcal executable")
    ap.add_argument("--out", required=True, help="output folder (refused if it exists, unless --force)")
    ap.add_argument("--force", action="store_true", help="replace an existing output folder")
    ap.add_argument("--runs", default="all", help="comma-separated runs (1-9, C1-C20) or 'all', 'table4', 'table5'")
    ap.add_argument("--extra", default="", help="extra bpmcal spb options for every run (one assumption varied)")
    ap.add_argument("--cylinder", default="80,80", help="BPM_coarse cylinder D,H in mm (default 80,80)")
    # 4.3 mm, read off Table 6: its 3e-7 s time step is stable for Table 6's bonds (kn 1670 GN/m3,
    # 6.4 mm discs, thesis Eq. 12-16) only on a bed of unit >= 3.75 mm (>= 3.8 mm at C7-C12's
    # kn 2004), and at 4.3 mm it is 0.74 of the stability limit 2 / omega_max, bpmcal's own margin
    # (0.7); the thesis ties its time step to the bond stiffness (5.2.1) and states no Rayleigh
    # fraction (3e-7 s is 1.6 % of the Rayleigh step here). Reasoning and quotes: docs/notes/
    # 2026-12-24-thesis-replication-2.md.
    ap.add_argument("--cylinder-unit", default="4.3", help="cylinder bed's nominal fraction radius, mm (default 4.3)")
    ap.add_argument("--tests4", type=int, default=0, help="tests per Table 4 run (default: the params file's)")
    ap.add_argument("--threads", type=int, default=2, help="threads per run (results do not depend on it)")
    ap.add_argument("--reuse", default="", help="tabulate the run folders of an earlier OUT instead of running")
    ap.add_argument("--data", default="data/spb-examples", help="folder of thesis_table{4,5}.toml")
    ap.add_argument("--rock", default="data/clusters/rock26mm.xyzr",
                    help="Table 4 rock: a cluster file, x y z r (m) a line (default data/clusters/rock26mm.xyzr), "
                         "or cylinder:D,H,UNIT (mm): a bonded cylinder of that bed, pressed on its ends")
    ap.add_argument("--self-test", action="store_true", help="check the analysis on hand-computed cases and exit")
    if "--self-test" in sys.argv[1:]:
        sys.exit(self_test())
    args = ap.parse_args()
    if not (os.path.isfile(args.bpmcal) and os.access(args.bpmcal, os.X_OK)):
        fail(f"--bpmcal: {args.bpmcal}: expected the bpmcal executable")
    if args.rock.startswith("cylinder:"):
        try:
            if len([float(x) for x in args.rock[len("cylinder:"):].split(",")]) != 3:
                raise ValueError
        except ValueError:
            fail(f"--rock: {args.rock}: expected cylinder:D,H,UNIT in mm, e.g. cylinder:23.2,23.2,0.73")
    elif not os.path.isfile(args.rock):
        fail(f"--rock: {args.rock}: expected a cluster file (x y z r in m, a line) or cylinder:D,H,UNIT (mm)")
    if args.runs in ("all", "table4", "table5"):
        want4 = [r[0] for r in TABLE4] if args.runs != "table5" else []
        want5 = [r[0] for r in TABLE5] if args.runs != "table4" else []
    else:
        names = [s.strip() for s in args.runs.split(",") if s.strip()]
        known = {r[0] for r in TABLE4} | {r[0] for r in TABLE5}
        bad = [n for n in names if n not in known]
        if bad:
            fail(f"--runs: {', '.join(bad)}: expected runs 1-9 (Table 4) or C1-C20 (Table 5)")
        want4 = [n for n in names if n in {r[0] for r in TABLE4}]
        want5 = [n for n in names if n in {r[0] for r in TABLE5}]
    if os.path.exists(args.out) and not args.force:
        fail(f"--out: {args.out} exists (--force replaces it)")
    tmp = args.out.rstrip("/") + ".partial"
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    # In the order asked (the decisive runs first when time is short), tabulated in table order.
    by4, by5 = {r[0]: r for r in TABLE4}, {r[0]: r for r in TABLE5}
    res4 = {n: run_one(args, by4[n], 4, os.path.join(tmp, "table4-run" + n)) for n in want4}
    res5 = {n: run_one(args, by5[n], 5, os.path.join(tmp, "table5-" + n)) for n in want5}
    rows4 = [res4[r[0]] for r in TABLE4 if r[0] in res4]
    rows5 = [res5[r[0]] for r in TABLE5 if r[0] in res5]
    head = ("| run | kn GN/m3 | ks GN/m3 | sigma_c MPa | tau_c MPa | peak force kN | peak / thesis | "
            "detected Fc kN | compression at peak % | mode | broken | wall s |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|")
    out = [f"# bpmcal against Quist (2012), Tables 4 and 5", "",
           f"extra options: `{args.extra}`" if args.extra else "extra options: none", ""]
    if rows4:
        r0 = rows4[0]
        out += [f"## Table 4, BPM_fine: {os.path.basename(args.rock)} at {r0['height_mm']:.2f} mm, {r0['spheres']} spheres, "
                f"{r0['bonds']} bonds, bond radius {r0['bond_radius']}, dt {r0['dt_s']:.3g} s",
                f"thesis: 13.29 MPa <-> ~{THESIS_F4_N:g} N (Eq. 19: D = "
                f"{1e3 * hiramatsu_oka_d(THESIS_F4_N, 13.29e6):.1f} mm); runs 5 and 6 near it; compression "
                "ratios ~10x the lab's", "", head] + [fmt_row(r, THESIS_F4_N) for r in rows4]
        out += [""] + order_text(rows4, THESIS_F4_N, ["5", "6"], "Table 4")
        out += common_factor_text(rows4, ["5", "6"], "Table 4") + [""]
        out += ["Table 4 bond breaks (plates: zone of one mean sphere diameter, "
                f"{rows4[0]['breaks'][0]['zone_mm']:.2f} mm):", "", BREAKS_HEAD] + [fmt_breaks_row(r) for r in rows4] + [""]
        out += drops_text(rows4, "Table 4")
    if rows5:
        r0 = rows5[0]
        out += [f"## Table 5, BPM_coarse: cylinder {args.cylinder} mm, unit {args.cylinder_unit} mm, {r0['spheres']} spheres, {r0['bonds']} bonds, "
                f"bond radius {r0['bond_radius']}, dt {r0['dt_s']:.3g} s",
                f"thesis: ~13.3 MPa <-> ~{THESIS_F5_N:g} N (Eq. 19: D = "
                f"{1e3 * hiramatsu_oka_d(THESIS_F5_N, 13.3e6):.1f} mm); C15 chosen", "", head]
        out += [fmt_row(r, THESIS_F5_N) for r in rows5]
        out += [""] + order_text(rows5, THESIS_F5_N, ["C15"], "Table 5") + [""]
        out += ["Table 5 bond breaks (plates: zone of one mean sphere diameter, "
                f"{rows5[0]['breaks'][0]['zone_mm']:.2f} mm):", "", BREAKS_HEAD] + [fmt_breaks_row(r) for r in rows5] + [""]
        out += drops_text(rows5, "Table 5")
    text = "\n".join(out)
    with open(os.path.join(tmp, "table.md"), "w", encoding="utf-8") as f:
        f.write(text)
    with open(os.path.join(tmp, "runs.json"), "w", encoding="utf-8") as f:
        json.dump({"extra": args.extra, "cylinder_mm": args.cylinder, "table4": rows4, "table5": rows5}, f, indent=1)
    if os.path.exists(args.out):
        shutil.rmtree(args.out)
    os.rename(tmp, args.out)
    print(text)


if __name__ == "__main__":
    main()
