"""Tolerance audit of a `granwave verify` report (report.json): for every compare row the
achieved |relative error| against its tolerance and the margin tolerance / error, flagging the
rows whose margin exceeds 10 (issue 16 item 6: a tolerance is either from theory, said in a
comment at the row, or at most 10x the error achieved). Band rows are listed with the distance of
the value to the nearer bound, as a share of the band. Exact rows (tolerance 0) are counted.

usage: /usr/bin/python3 verification/tolerance_audit.py REPORT.json [--all] [--csv FILE]
"""
import csv
import json
import math
import sys


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    report = json.load(open(argv[1]))
    show_all = "--all" in argv
    csv_file = argv[argv.index("--csv") + 1] if "--csv" in argv else None
    table = []
    exact = 0
    for r in report["rows"]:
        if r["kind"] == "compare":
            tol, err = r["tolerance"], r["rel_error"]
            if tol is None or err is None:
                continue
            if tol == 0.0:
                exact += 1
                continue
            err = abs(err)
            margin = tol / err if err > 0.0 else math.inf
            table.append((r["name"], r["quantity"], "compare", err, tol, margin, r["pass"]))
        elif r["kind"] == "band":
            lo, hi, v = r["lower"], r["upper"], r["simulated"]
            if lo is None or hi is None or v is None:
                continue
            width = hi - lo
            share = min(v - lo, hi - v) / width if math.isfinite(width) and width > 0 else math.nan
            table.append((r["name"], r["quantity"], "band", v, f"[{lo:g}, {hi:g}]", share,
                          r["pass"]))
    compares = [t for t in table if t[2] == "compare"]
    loose = [t for t in compares if t[5] > 10.0]
    print(f"{report['mode']} mode, git {report['git']}: {len(compares)} compare rows with a "
          f"tolerance, {exact} exact rows (tolerance 0), "
          f"{sum(t[2] == 'band' for t in table)} band rows")
    print(f"compare rows with tolerance > 10x the achieved error: {len(loose)}")
    print(f"{'check':24s} {'quantity':58s} {'|error|':>10s} {'tolerance':>10s} {'margin':>9s}")
    for t in sorted(compares if show_all else loose, key=lambda t: -t[5]):
        print(f"{t[0]:24s} {t[1][:58]:58s} {t[3]:10.2e} {t[4]:10.1e} {t[5]:9.1f}")
    if csv_file:
        with open(csv_file + ".tmp", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["check", "quantity", "kind", "value_or_error", "tolerance_or_band",
                        "margin_or_band_share", "pass"])
            for t in table:
                w.writerow(t)
        import os
        os.replace(csv_file + ".tmp", csv_file)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
