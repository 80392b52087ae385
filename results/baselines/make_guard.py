#!/usr/bin/env python3
"""Measure the guard study and write results/baselines/guard.toml.

The guard study (studies/guard.toml) is deterministic: the same build gives the same bytes on
every run. What can legitimately move its numbers is floating-point rounding that another
compiler or libm version may do differently: the closed loop (operator, IK, physics) amplifies
a last-bit difference into a different trajectory, much as a different seed does. So each
threshold is the value measured at the committed seed, moved by twice the standard deviation of
that value across SEEDS other seeds of the same design (the spread of a fresh draw), on the side
that means "worse". A change that makes recognition or assistance worse by more than that fails.

Usage (from the package root, after `cargo build --release`):
    python3 results/baselines/make_guard.py
Needs only the program and Python's standard library.
"""
import csv
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PROGRAM = os.path.join(ROOT, "target", "release", "intent-teleop")
STUDY = os.path.join(ROOT, "studies", "guard.toml")
OUT = os.path.join(ROOT, "results", "baselines", "guard.toml")
SEEDS = [101, 102, 103, 104, 105, 106, 107, 108]
K = 2.0

# (metric, mode, skill, direction): "floor" = must stay at least, "ceiling" = at most,
# "near" = within the margin either way. Every check is one-sided where better is one way, so a
# change that improves recognition or assistance passes (and the baseline is then re-measured).
CHECKS = [
    ("hmm_accuracy", None, None, "floor"),
    ("hmm_object_accuracy", None, None, "floor"),
    ("hmm_accuracy", None, "skilled", "floor"),
    ("hmm_accuracy", None, "unskilled", "floor"),
    ("hmm_fluctuations", None, None, "ceiling"),
    ("hmm_fluctuations", None, "unskilled", "ceiling"),
    ("max_projection_accuracy", None, None, "floor"),
    ("success_rate", None, None, "floor"),
    ("success_rate", "hmm", None, "floor"),
    ("success_rate", "oracle", None, "floor"),
    # Mean completion time, a timed-out trial counting at the timeout: a ceiling, since only
    # slower assistance (or fewer successes) raises it.
    ("completion_time_s", "hmm", None, "ceiling"),
    ("completion_time_s", "max-projection", None, "ceiling"),
    ("completion_time_s", "oracle", None, "ceiling"),
]


def run(study_text, name):
    d = tempfile.mkdtemp(prefix="guard-")
    path = os.path.join(os.path.dirname(STUDY), f".{name}.toml")
    with open(path, "w") as f:
        f.write(study_text)
    try:
        subprocess.run([PROGRAM, "run", path, "--out", d, "--force", "--quiet"], check=True,
                       stdout=subprocess.DEVNULL)
    finally:
        os.remove(path)
    with open(os.path.join(d, "trials.csv")) as f:
        return list(csv.DictReader(f))


def value(rows, metric, mode, skill):
    sel = [r for r in rows if (mode is None or r["mode"] == mode)
           and (skill is None or r["skill"] == skill)]
    if metric == "success_rate":
        v = [float(r["success"]) for r in sel]
    else:
        v = [float(r[metric]) for r in sel if r[metric] != "NaN"]
    return sum(v) / len(v)


def main():
    text = open(STUDY).read()
    seed = int(re.search(r"^seed = (\d+)", text, re.M).group(1))
    timeout = float(re.search(r"^timeout_s = ([0-9.]+)", text, re.M).group(1))
    measured = run(text, "guard-committed")
    spreads = []
    for s in SEEDS:
        other = re.sub(r"^seed = \d+", f"seed = {s}", text, flags=re.M)
        spreads.append(run(other, f"guard-seed-{s}"))
        print(f"seed {s} done", file=sys.stderr)
    lines = [
        "# The regression guard: `intent-teleop check RESULTS --baseline results/baselines/guard.toml`",
        "# on the results of studies/guard.toml; `cargo test` runs both (tests/regression_guard.rs).",
        "# Written by results/baselines/make_guard.py: each threshold is the value measured at the",
        f"# study's seed ({seed}) moved by {K:g} standard deviations of that value across seeds",
        f"# {SEEDS[0]}-{SEEDS[-1]} (the spread a different draw gives; the study itself is",
        "# deterministic for one build, so the margin is for floating-point rounding that another",
        "# compiler or libm may do differently and that the closed loop amplifies like a change of",
        "# seed). A margin of 2 sd lets a real loss smaller than that pass: the guard catches",
        "# regressions of about a seed's spread or more.",
        'study = "guard"',
        f"seed = {seed}",
        f"trials = {len(measured)}",
        f'note = "thresholds: value at seed {seed} -+ {K:g} sd over {len(SEEDS)} other seeds (make_guard.py)"',
        "",
        "[[check]]",
        'metric = "hmm_fluctuations"',
        'below = "max_projection_fluctuations"',
    ]
    for metric, mode, skill, direction in CHECKS:
        v = value(measured, metric, mode, skill)
        sd = statistics.stdev([value(r, metric, mode, skill) for r in spreads])
        m = K * sd
        lines.append("")
        lines.append(f"# measured {v:.4f}, seed-to-seed sd {sd:.4f}")
        bound = v - m if direction == "floor" else v + m
        what = f"{metric}" + (f" [{mode}]" if mode else "") + (f" [{skill}]" if skill else "")
        if direction == "floor" and bound <= 0.0:
            lines.append(f"# {what}: a floor {bound:.4f} is no floor at all; not checked")
            continue
        if direction == "ceiling" and metric == "completion_time_s" and bound >= timeout:
            lines.append(f"# {what}: a ceiling {bound:.4f} s at or above the {timeout:g} s "
                         "timeout cannot fail; not checked")
            continue
        lines.append("[[check]]")
        lines.append(f'metric = "{metric}"')
        if mode:
            lines.append(f'mode = "{mode}"')
        if skill:
            lines.append(f'skill = "{skill}"')
        digits = 4
        if sd == 0.0:
            # No seed moved it (a rate every seed gives the same): a margin of one trial's
            # worth, so the check is not stricter than the study can resolve.
            n = sum(1 for r in measured if (mode is None or r["mode"] == mode)
                    and (skill is None or r["skill"] == skill))
            m = 1.0 / n if metric == "success_rate" else 0.0
        if direction == "floor":
            lines.append(f"at_least = {round(v - m, digits)}")
        elif direction == "ceiling":
            lines.append(f"at_most = {round(v + m, digits)}")
        else:
            lines.append(f"near = {round(v, digits)}")
            lines.append(f"tolerance = {round(m, digits)}")
    with open(OUT, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {OUT}", file=sys.stderr)


if __name__ == "__main__":
    main()
