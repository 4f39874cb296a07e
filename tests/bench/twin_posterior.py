#!/usr/bin/env python3
"""Twins across the parameter ranges: does the posterior cover the truth? (a benchmark, not a test)

For each of N truths drawn across the ranges of the main job's spec (data/calibration/default.toml;
every free parameter's coded level uniform in [-0.7, 0.7], log-scaled ones in log):
  1. the shipped material record (data/materials/kallered-synthetic-bpm.toml: its templates,
     resting poses and protocol) with the truth's bond and contact parameters, and the mass scale
     the calibration's wave-speed rule gives them, becomes a library record;
  2. `bpmcal spb` runs as many "lab" tests as the lab set has (116) with it, heights drawn from the
     lab set, on another batch seed than the calibration's;
  3. the main job's spec calibrates them back;
  4. the posterior's 95 % intervals (calibration.json, "posterior") are compared with the truth.
It prints one row per twin and parameter, then coverage (intervals holding the truth, of all
free parameters and of the identified ones) and the mean relative error of each posterior median;
then one row per twin and named combination ("strength": sigma_c x radius_multiplier^a x
tau_ratio^b x exp(c strength_cov), "stiffness": shear_modulus x kn^c, the exponents the posterior's own best-known
products), with the truth's value of the same product, its relative error, its 95 % half-width
and whether the interval holds it; and each twin's largest R-hat, least effective sample size and
the emulators' predicted R2.

Usage: python3 tests/bench/twin_posterior.py [--resume] BPMCAL OUT_DIR N [FIRST_SEED [SPEC]]   (docs/validation.md)
SPEC: a spec in data/calibration/ (default default.toml; curves.toml adds the curve targets).
--resume: a twin already calibrated is calibrated again with `calibrate --resume` on its store
(only what the store lacks is simulated: a new stage's runs), instead of being read as it is.
Needs only the standard library (tomllib: Python 3.11).
"""
import json
import math
import os
import random
import re
import subprocess
import sys
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def factors(spec):
    out = []
    for name, v in spec["parameters"].items():
        if isinstance(v, dict) and "low" in v:
            out.append((name, float(v["low"]), float(v["high"]), v.get("scale", "linear")))
    return out


def natural(low, high, scale, coded):
    t = (coded + 1.0) / 2.0
    if scale == "log":
        return math.exp(math.log(low) + t * (math.log(high) - math.log(low)))
    return low + t * (high - low)


def strength(mean, cov):
    # calibration/calibrate/calibration_parameters.cpp, spread(): a truncated normal around mean.
    if cov <= 0.0:
        return repr(mean)
    sd = cov * mean
    return ('{ kind = "truncated_normal", mean = %r, sd = %r, low = %r, high = %r }'
            % (mean, sd, max(0.05 * mean, mean - 2.5 * sd), mean + 2.5 * sd))


def draft(truth, name):
    text = open(os.path.join(ROOT, "data/materials/kallered-synthetic-bpm.toml")).read()
    text = re.sub(r'(?m)^checksum = .*\n', "", text)
    text = re.sub(r'(?m)^name = .*$', 'name = "%s"' % name, text, count=1)
    kn = truth["kn"]
    sigma = truth["sigma_c"]
    sub = {
        "kn": repr(kn),
        "ks": repr(truth["ks_ratio"] * kn),
        "radius_multiplier": repr(truth["radius_multiplier"]),
        "sigma_c": strength(sigma, truth["strength_cov"]),
        "tau_c": strength(truth["tau_ratio"] * sigma, truth["strength_cov"]),
        "shear_modulus": repr(truth["shear_modulus"]),
        # The calibration's wave-speed rule (data/calibration/default.toml, [mass_scaling]).
        "mass_scale": repr(max(1.0, kn / 1670e9, truth["shear_modulus"] / 5.571e8)),
    }
    for key, value in sub.items():
        text, n = re.subn(r'(?m)^%s = [^#\n]*' % key, "%s = %s  " % (key, value), text, count=1)
        if n != 1:
            sys.exit("twin_posterior: the record has no line '%s = '" % key)
    return text


def run(cmd, log):
    with open(log, "w") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.exit("twin_posterior: %s failed (see %s)" % (" ".join(cmd[:2]), log))


RESUME = "--resume" in sys.argv
if RESUME:
    sys.argv.remove("--resume")


def twin(binary, out, seed, spec_path, facs):
    rng = random.Random(seed)
    truth = {name: natural(lo, hi, sc, rng.uniform(-0.7, 0.7)) for name, lo, hi, sc in facs}
    folder = os.path.join(out, "twin-%d" % seed)
    lib = os.path.join(folder, "library")
    os.makedirs(lib, exist_ok=True)
    with open(os.path.join(folder, "truth.json"), "w") as f:
        json.dump(truth, f, indent=2)
    cal = os.path.join(folder, "calibration", "calibration.json")
    if not os.path.exists(cal):
        name = "twin-%d" % seed
        d = os.path.join(folder, "draft.toml")
        open(d, "w").write(draft(truth, name))
        run([binary, "library", "add", d, "--library", lib, "--force"], os.path.join(folder, "library.log"))
        run([binary, "spb", "--material", name, "--library", lib, "--tests", "116", "--seed", str(seed),
             "--heights-from", os.path.join(ROOT, "data/spb/kallered-synthetic"), "--out", os.path.join(folder, "lab"),
             "--force", "--quiet"], os.path.join(folder, "spb.log"))
        s = open(spec_path).read()
        s = re.sub(r'(?m)^dataset = .*$', 'dataset = "%s"' % os.path.join(folder, "lab"), s)
        s = s.replace('"../', '"%s/data/' % ROOT).replace('base = "base.toml"', 'base = "%s/data/calibration/base.toml"' % ROOT)
        sp = os.path.join(folder, "spec.toml")
        open(sp, "w").write(s)
        run([binary, "calibrate", "--spec", sp, "--out", os.path.join(folder, "calibration"), "--no-best", "--force",
             "--quiet"], os.path.join(folder, "calibrate.log"))
    elif RESUME:
        run([binary, "calibrate", "--spec", os.path.join(folder, "spec.toml"), "--out", os.path.join(folder, "calibration"),
             "--no-best", "--resume", "--quiet"], os.path.join(folder, "calibrate-resume.log"))
    return truth, json.load(open(cal))


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    binary, out, n = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), int(sys.argv[3])
    first = int(sys.argv[4]) if len(sys.argv) > 4 else 5101
    spec_path = os.path.join(ROOT, "data/calibration", sys.argv[5] if len(sys.argv) > 5 else "default.toml")
    spec = tomllib.load(open(spec_path, "rb"))
    facs = factors(spec)
    rows, errors, combos, conv = [], {}, [], []
    print("%-7s %-18s %12s %12s %12s %12s %6s %s" % ("twin", "parameter", "truth", "median", "lower95", "upper95", "cover", "identified"))
    for seed in range(first, first + n):
        truth, c = twin(binary, out, seed, spec_path, facs)
        post = c.get("posterior", {})
        if not post.get("ran"):
            print("%-7d posterior not computed: %s" % (seed, post.get("message", "no posterior section")))
            continue
        conv.append((seed, post.get("max_r_hat", float("nan")), post.get("min_effective_sample_size", float("nan")),
                     {e["target"]: e["predicted_r2"] for e in post.get("emulators", [])}))
        for k in post.get("combinations", []):
            value = 1.0
            for name, power in k["exponents"].items():
                value *= math.exp(power * truth[name]) if name in k.get("linear", []) else truth[name] ** power
            combos.append((seed, k, value))
        for p in post["parameters"]:
            t = truth[p["name"]]
            inside = p["lower95"] <= t <= p["upper95"]
            rows.append((p["name"], inside, not p["not_identified"]))
            if t != 0.0:
                errors.setdefault(p["name"], []).append(p["median"] / t - 1.0)
            print("%-7d %-18s %12.4g %12.4g %12.4g %12.4g %6s %s" % (seed, p["name"], t, p["median"], p["lower95"],
                  p["upper95"], "yes" if inside else "NO", "yes" if not p["not_identified"] else "no"))
    if not rows:
        sys.exit("twin_posterior: no posterior to compare")
    cov_all = sum(r[1] for r in rows) / len(rows)
    ident = [r for r in rows if r[2]]
    print("\ncoverage of the 95 %% intervals: %d of %d (%.0f %%)" % (sum(r[1] for r in rows), len(rows), 100 * cov_all))
    if ident:
        print("  of the identified parameters: %d of %d (%.0f %%)" % (sum(r[1] for r in ident), len(ident),
              100 * sum(r[1] for r in ident) / len(ident)))
    for name, e in errors.items():
        print("mean relative error of the posterior median, %-18s %+6.1f %% (%d twins)" % (name, 100 * sum(e) / len(e), len(e)))
    print_combinations(combos)
    print("\n%-7s %8s %8s  %s" % ("twin", "R-hat", "min ESS", "emulators' predicted R2"))
    for seed, rhat, ess, r2 in conv:
        print("%-7d %8.3f %8.0f  %s" % (seed, rhat, ess, ", ".join("%s %.3f" % (k, v) for k, v in r2.items())))


def print_combinations(combos):
    if not combos:
        return
    print("\n%-7s %-27s %-48s %11s %11s %7s %8s %8s %s" % ("twin", "group", "product", "truth", "median", "error", "+-95%",
                                                          "floor", "cover"))
    by = {}
    for seed, k, value in combos:
        err = k["median"] / value - 1.0
        inside = k["lower95"] <= value <= k["upper95"]
        # The lab's floor (posterior_stage.hpp): the half-width the lab's errors alone leave; NaN when not written.
        floor = k.get("lab_floor_half_width95")
        floor = float("nan") if floor is None else floor
        by.setdefault(k["label"], []).append((err, k["relative_half_width95"], inside, floor))
        product = " x ".join(("exp(%.2f %s)" % (power, name)) if name in k.get("linear", []) else ("%s^%.2f" % (name, power))
                             for name, power in k["exponents"].items())
        print("%-7d %-27s %-48s %11.4g %11.4g %+6.1f%% %7.1f%% %7.1f%% %s" % (seed, k["label"], product, value, k["median"],
              100 * err, 100 * k["relative_half_width95"], 100 * floor, "yes" if inside else "NO"))
    for label, v in by.items():
        print("%-27s combination: mean error %+.1f %%, mean |error| %.1f %%, mean 95 %% half-width %.1f %% (the lab's floor"
              " %.1f %%), covered %d of %d"
              % (label, 100 * sum(e for e, _, _, _ in v) / len(v), 100 * sum(abs(e) for e, _, _, _ in v) / len(v),
                 100 * sum(w for _, w, _, _ in v) / len(v), 100 * sum(f for _, _, _, f in v) / len(v),
                 sum(c for _, _, c, _ in v), len(v)))


if __name__ == "__main__":
    main()
