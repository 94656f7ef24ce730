#!/usr/bin/python3
"""The estimators' comparison table of docs/estimators.md, from the runs.csv of one or more studies.

Usage: estimator_table.py LABEL=STUDY_DIR [LABEL=STUDY_DIR ...]

Per study (a vehicle's reference study, matched or with a model mismatch) and estimator: the P50 and
P95 of the absolute final mass error over its runs, the median time to ±5 %, the mean availability
(share of the scored time with a valid mass) and how many runs ended without a valid mass. A run
that ends without a valid estimate counts as an infinite error, so a P95 over runs of which more than
5 % end so reads "-": the estimator does not stand behind a value there. Nearest-rank percentiles.
"""
import csv
import math
import os
import sys


def nearest_rank(values, p):
    ordered = sorted(values)
    return ordered[max(0, math.ceil(p / 100.0 * len(ordered)) - 1)]


def number(text):
    return float(text) if text not in ("", "NaN", "nan") else math.nan


def fmt(x, spec):
    return "-" if not math.isfinite(x) else format(x, spec)


def rows_of(study_dir):
    with open(os.path.join(study_dir, "runs.csv")) as f:
        return list(csv.DictReader(f))


def main(args):
    if not args or any("=" not in a for a in args):
        sys.exit(__doc__)
    print("| study | estimator | runs | final error P50 [%] | final error P95 [%] | time to ±5 % P50 [s] | availability [%] | no valid mass at the end |")
    print("|---|---|---|---|---|---|---|---|")
    for arg in args:
        label, study_dir = arg.split("=", 1)
        by_estimator = {}
        for r in rows_of(study_dir):
            by_estimator.setdefault(r["estimator"], []).append(r)
        for estimator, rows in by_estimator.items():
            errors = [abs(number(r["final_mass_error_pct"])) for r in rows]
            errors = [e if math.isfinite(e) else math.inf for e in errors]
            times = [number(r["time_to_5pct_s"]) for r in rows]
            times = [t if math.isfinite(t) else math.inf for t in times]
            availability = sum(number(r["valid_share"]) for r in rows) / len(rows)
            ended_invalid = sum(1 for e in errors if math.isinf(e))
            print(f"| {label} | {estimator} | {len(rows)} | {fmt(nearest_rank(errors, 50), '.2f')} | "
                  f"{fmt(nearest_rank(errors, 95), '.2f')} | {fmt(nearest_rank(times, 50), '.0f')} | "
                  f"{100.0 * availability:.1f} | {ended_invalid} |")


if __name__ == "__main__":
    main(sys.argv[1:])
