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

# Each check: the metric, and optionally the mode and skill it selects, `paired_with` (per
# simulated person, this mode minus that one), `ratio_to` (per trial, this metric over that
# one), the statistic over the per-trial or per-pair values ("mean" or "median"), and the side
# that means worse: "floor" (must stay at least), "ceiling" (at most). Success floors come from
# a binomial bound instead of the seed-to-seed spread (see success_floor).
MODES = ["unassisted", "max-projection", "hmm", "goal", "oracle"]
CHECKS = (
    [dict(metric="success_rate", mode=m, direction="floor") for m in MODES]
    + [dict(metric="completion_time_s", mode=m, direction="ceiling") for m in MODES]
    + [
        # Assistance makes the same person faster (median of the per-person differences).
        dict(metric="completion_time_s", mode=m, paired_with="unassisted", statistic="median",
             direction="ceiling", below_zero=True)
        for m in ["hmm", "max-projection", "goal", "oracle"]
    ]
    + [
        dict(metric="hmm_accuracy", skill=k, direction="floor") for k in ["skilled", "unskilled"]
    ]
    + [
        dict(metric="hmm_object_accuracy", skill=k, direction="floor")
        for k in ["skilled", "unskilled"]
    ]
    + [
        dict(metric=m, mode="hmm", skill=k, direction="floor")
        for m in ["hmm_accuracy", "hmm_object_accuracy"]
        for k in ["skilled", "unskilled"]
    ]
    + [
        dict(metric="hmm_late_accuracy", mode="hmm", direction="floor"),
        dict(metric="hmm_accuracy", mode="hmm", direction="floor"),
        dict(metric="hmm_object_accuracy", mode="hmm", direction="floor"),
        # The last answer right (so a time to stable recognition exists) and the coverage:
        # the means over trials with a value are blind to trials that lose theirs.
        dict(metric="hmm_final_right", direction="floor"),
        dict(metric="hmm_final_right", mode="hmm", direction="floor"),
        dict(metric="hmm_coverage", direction="floor"),
        # The HMM changes its answer a fraction as often as maximum projection on the same
        # motion (median over trials of the per-trial ratio).
        dict(metric="hmm_fluctuations", ratio_to="max_projection_fluctuations",
             statistic="median", direction="ceiling"),
        dict(metric="hmm_fluctuations", direction="ceiling"),
        dict(metric="hmm_time_to_stable_s", direction="ceiling"),
        dict(metric="max_projection_accuracy", direction="floor"),
        # Assistance acts, and towards its own recogniser's answer.
        dict(metric="assisted_fraction", mode="hmm", direction="floor"),
        dict(metric="assisted_fraction", mode="max-projection", direction="floor"),
        dict(metric="assist_follows_hmm", mode="hmm", direction="floor", exact=True),
        dict(metric="assist_follows_max_projection", mode="max-projection", direction="floor",
             exact=True),
        # Goal inference on the same motion, and its assistance.
        dict(metric="goal_accuracy", skill="skilled", direction="floor"),
        dict(metric="goal_accuracy", skill="unskilled", direction="floor"),
        dict(metric="goal_late_accuracy", direction="floor"),
        dict(metric="goal_final_right", direction="floor"),
        # (No coverage check: goal inference answers from its second tick, so its coverage is
        # 1 - 1/ticks and a floor on it would fail when trials get shorter.)
        dict(metric="goal_fluctuations", direction="ceiling"),
        dict(metric="goal_time_to_stable_s", direction="ceiling"),
        dict(metric="assisted_fraction", mode="goal", direction="floor"),
        dict(metric="assist_follows_goal", mode="goal", direction="floor", exact=True),
    ]
)
# Every check above is on the trials without a change of mind; the ones below on the trials in
# which the simulated person changes their mind (the study's [change_of_mind]).
for c in CHECKS:
    c.setdefault("trials", "direct")
CHANGE = "change-of-mind"
CHANGE_MODES = ["unassisted", "hmm", "goal"]  # the guard study's [change_of_mind] modes
CHECKS += (
    [dict(metric="success_rate", mode=m, trials=CHANGE, direction="floor") for m in CHANGE_MODES]
    + [
        dict(metric="completion_time_s", mode=m, paired_with="unassisted", statistic="median",
             trials=CHANGE, direction="ceiling", below_zero=True)
        for m in CHANGE_MODES[1:]
    ]
    + [
        # How soon after the change each recogniser first names the new target's object
        # (median over the trials where it did), and how often its answers are right (each
        # tick judged against what the person heads for on it).
        dict(metric=f"{r}_switch_time_s", statistic="median", trials=CHANGE,
             direction="ceiling")
        for r in ["hmm", "goal", "max_projection"]
    ]
    + [
        dict(metric=m, skill=k, trials=CHANGE, direction="floor")
        for m in ["hmm_accuracy", "hmm_object_accuracy", "goal_accuracy"]
        for k in ["skilled", "unskilled"]
    ]
)
# One-sided confidence of the success floors.
SUCCESS_CONFIDENCE = 0.99


def success_floor(k, n):
    """The one-sided Clopper-Pearson lower bound on a success probability after k of n: the p
    at which k or more successes have probability 1 - SUCCESS_CONFIDENCE (found by bisection on
    the binomial tail). A run whose rate falls below it is unlikely (at that confidence) to come
    from a program as good as the measured one."""
    if k == 0:
        return 0.0
    alpha = 1.0 - SUCCESS_CONFIDENCE

    def tail(p):
        return sum(math.comb(n, i) * p**i * (1 - p) ** (n - i) for i in range(k, n + 1))

    lo, hi = 0.0, k / n
    for _ in range(100):
        mid = (lo + hi) / 2
        if tail(mid) < alpha:
            lo = mid
        else:
            hi = mid
    return lo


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


def changes_mind(r):
    return r.get("first_target", "") != ""


def selected(rows, c):
    kind = c.get("trials")
    return [r for r in rows if (c.get("mode") is None or r["mode"] == c["mode"])
            and (c.get("skill") is None or r["skill"] == c["skill"])
            and (kind is None or changes_mind(r) == (kind == CHANGE))]


def number(r, metric):
    if metric == "success_rate":
        return float(r["success"])
    if metric in ("hmm_final_right", "goal_final_right"):
        stable = r[metric.replace("final_right", "time_to_stable_s")]
        return 0.0 if stable == "NaN" else 1.0
    v = float(r[metric])
    return v


def values(rows, c):
    """The per-trial or per-pair values a check summarises (NaN left out)."""
    metric = c["metric"]
    sel = selected(rows, c)
    out = []
    for r in sel:
        x = number(r, metric)
        if c.get("paired_with"):
            def person(t):
                return (t["scene"], t["subject"], t["target"], t.get("first_target", ""),
                        t["repetition"])
            other = [o for o in rows if o["mode"] == c["paired_with"] and person(o) == person(r)]
            if not other:
                continue
            x = x - number(other[0], metric)
        elif c.get("ratio_to"):
            y = number(r, c["ratio_to"])
            if math.isnan(y) or math.isnan(x) or (x == 0 and y == 0):
                continue
            x = math.inf if y == 0 else x / y
        if not math.isnan(x):
            out.append(x)
    return out


def value(rows, c):
    v = values(rows, c)
    if c.get("statistic") == "median":
        return statistics.median(v)
    return sum(v) / len(v)


def mean_time(rows, mode):
    v = [float(r["completion_time_s"]) for r in rows if r["mode"] == mode and not changes_mind(r)]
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
        "# regressions of about a seed's spread or more. Success floors are instead the one-sided",
        f"# {SUCCESS_CONFIDENCE:.0%} Clopper-Pearson lower bound on the measured successes, and the",
        "# assist_follows checks hold by construction (no margin). `check` refuses any threshold",
        "# that could not fail.",
        "#",
        "# What it catches (tests/guard_sabotage.rs makes each with a study or model file setting",
        "# and shows `check` exit 1): the HMM never confident (assisted_fraction [hmm], the HMM",
        "# time checks); no assistance, s_u = s_d = 1 (every assisted mode's time ceiling and",
        "# paired time check); HMM mode assisting towards maximum projection's answer",
        "# (assist_follows_hmm [hmm], the HMM time checks); goal-inference mode assisting towards",
        "# the HMM's answer (assist_follows_goal [goal]); goal inference blind to rotation, rho 0 at",
        "# the fitted beta (goal accuracy per skill and over the second half, assisted_fraction [goal],",
        "# the goal time ceiling); the emission rates permuted among each",
        "# shape's grasps (HMM accuracy per skill and in HMM mode, time to stable); a forgetting",
        "# factor of 0.5, the smallest the settings accept (accuracy, object accuracy, the change",
        "# ratio, assisted_fraction [hmm]); a forgetting factor of 1, nothing forgotten, which only",
        "# the trials whose people change their mind catch (the HMM's median switch time 3.57 s",
        "# against 2.15 s, skilled HMM accuracy there 0.580 against 0.708). On the direct trials",
        "# forgetting nothing passes every check, most HMM ones better (skilled HMM accuracy 0.872",
        "# against 0.868, object accuracy 0.932 against 0.923): everything the HMM has seen points",
        "# the same way, and a one-sided guard lets an improvement pass.",
        "# Checks marked trials = \"direct\" take the trials without a change of mind, trials =",
        "# \"change-of-mind\" the others (the study's [change_of_mind], 3 s in).",
        "# What it cannot: whether",
        "# maximum-projection assistance is slower than HMM assistance (SPEC section 13) is a",
        "# finding to measure, not a check: a sabotage caught only by it is not guarded (at seed",
        f"# {seed}: maximum-projection assistance {mean_time(measured, 'max-projection'):.2f} s against HMM "
        f"assistance {mean_time(measured, 'hmm'):.2f} s, mean completion time).",
        'study = "guard"',
        f"seed = {seed}",
        f"trials = {len(measured)}",
        f'note = "thresholds: value at seed {seed} -+ {K:g} sd over {len(SEEDS)} other seeds; success floors binomial (make_guard.py)"',
    ]
    for c in CHECKS:
        metric, direction = c["metric"], c["direction"]
        if not values(measured, c):
            sys.exit(f"no trial of the guard study has a value for {c}")
        v = value(measured, c)
        n = len(values(measured, c))
        unit = "pairs" if c.get("paired_with") else "trials"
        statistic = c.get("statistic", "mean")
        what = (f"{metric}" + (f" - [{c['paired_with']}]" if c.get("paired_with") else "")
                + (f" / {c['ratio_to']}" if c.get("ratio_to") else "")
                + (f" [{c['mode']}]" if c.get("mode") else "")
                + (f" [{c['skill']}]" if c.get("skill") else ""))
        lines.append("")
        what += f" [{c['trials']}]" if c.get("trials") else ""
        if metric == "success_rate":
            k = round(v * n)
            bound = success_floor(k, n)
            lines.append(f"# {what}: {k} of {n} trials; floor the one-sided "
                         f"{SUCCESS_CONFIDENCE:.0%} Clopper-Pearson lower bound")
        elif c.get("exact"):
            bound = v
            lines.append(f"# {what}: {statistic} of {n} {unit}, {v:.4f}; holds by construction "
                         "(every assisted tick towards the mode's recogniser), no margin")
        else:
            sd = statistics.stdev([value(r, c) for r in spreads])
            m = K * sd
            bound = v - m if direction == "floor" else v + m
            lines.append(f"# {what}: {statistic} of {n} {unit}, measured {v:.4f}, "
                         f"seed-to-seed sd {sd:.4f}")
            if c.get("below_zero") and bound >= 0.0:
                lines.append(f"# the ceiling {bound:.4f} would let assistance be no faster: "
                             "held at 0 instead")
                bound = 0.0
        if direction == "floor" and bound <= 0.0:
            lines.append(f"# a floor {bound:.4f} is no floor at all; not checked")
            continue
        if direction == "ceiling" and metric == "completion_time_s" and not c.get(
                "paired_with") and bound >= timeout:
            lines.append(f"# a ceiling {bound:.4f} s at or above the {timeout:g} s "
                         "timeout cannot fail; not checked")
            continue
        if metric.endswith("accuracy") or metric in ("success_rate", "assisted_fraction",
                                                     "hmm_final_right", "hmm_coverage",
                                                     "goal_final_right", "goal_coverage") \
                or "follows" in metric:
            if direction == "ceiling" and bound >= 1.0 or direction == "floor" and bound <= 0.0:
                continue
        lines.append("[[check]]")
        lines.append(f'metric = "{metric}"')
        for key in ["mode", "skill", "paired_with", "ratio_to", "trials"]:
            if c.get(key):
                lines.append(f'{key} = "{c[key]}"')
        if c.get("statistic"):
            lines.append(f'statistic = "{c["statistic"]}"')
        digits = 4
        if direction == "floor":
            lines.append(f"at_least = {math.floor(bound * 10**digits) / 10**digits}")
        else:
            lines.append(f"at_most = {math.ceil(bound * 10**digits) / 10**digits}")
    with open(OUT, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {OUT}", file=sys.stderr)


if __name__ == "__main__":
    main()
