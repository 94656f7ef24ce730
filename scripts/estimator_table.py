#!/usr/bin/python3
"""The estimators' comparison table of docs/estimators.md, from the runs.csv of one or more studies.

Usage: estimator_table.py LABEL=STUDY_DIR[:COLUMN=VALUE] [LABEL=STUDY_DIR[:COLUMN=VALUE] ...]

A COLUMN=VALUE keeps the runs.csv rows whose column holds that value (e.g. payload_kg=11000).

Per study (a vehicle's reference study, matched or with a model mismatch) and estimator: the P50 and
P95 of the absolute final mass error over its runs, the median time to ±5 %, the mean availability
(share of the scored time with a valid mass) and how many runs ended without a valid mass. A run
that ends without a valid estimate counts as an infinite error, so a P95 over runs of which more than
5 % end so reads "-": the estimator does not stand behind a value there. Nearest-rank percentiles.
The rolling-resistance column is the absolute final error of C_r (a track's f), for the estimators
that give one.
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
    print("| study | estimator | runs | final error P50 [%] | final error P95 [%] | time to ±5 % P50 [s] | availability [%] "
          "| no valid mass at the end | C_r final error P50 / P95 [1e-3] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for arg in args:
        label, study_dir = arg.split("=", 1)
        study_dir, _, keep = study_dir.partition(":")
        column, _, value = keep.partition("=")
        by_estimator, failed = {}, {}
        for r in rows_of(study_dir):
            if column and r.get(column) != value:
                continue
            if r["status"] != "ok":  # summary.csv leaves failed runs out too; they are counted apart
                failed[r["estimator"]] = failed.get(r["estimator"], 0) + 1
                continue
            by_estimator.setdefault(r["estimator"], []).append(r)
        for estimator, rows in by_estimator.items():
            errors = [abs(number(r["final_mass_error_pct"])) for r in rows]
            errors = [e if math.isfinite(e) else math.inf for e in errors]
            times = [number(r["time_to_5pct_s"]) for r in rows]
            times = [t if math.isfinite(t) else math.inf for t in times]
            availability = sum(number(r["valid_share"]) for r in rows) / len(rows)
            ended_invalid = sum(1 for e in errors if math.isinf(e))
            rr = [abs(number(r["final_rolling_resistance_error"])) * 1e3 for r in rows]
            rr_text = "-" if all(math.isnan(x) for x in rr) else \
                f"{fmt(nearest_rank([x if math.isfinite(x) else math.inf for x in rr], 50), '.2f')} / " \
                f"{fmt(nearest_rank([x if math.isfinite(x) else math.inf for x in rr], 95), '.2f')}"
            runs = f"{len(rows)}" + (f" ({failed[estimator]} failed)" if estimator in failed else "")
            print(f"| {label} | {estimator} | {runs} | {fmt(nearest_rank(errors, 50), '.2f')} | "
                  f"{fmt(nearest_rank(errors, 95), '.2f')} | {fmt(nearest_rank(times, 50), '.0f')} | "
                  f"{100.0 * availability:.1f} | {ended_invalid} | {rr_text} |")


if __name__ == "__main__":
    main(sys.argv[1:])
