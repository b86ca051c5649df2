#!/usr/bin/python3
"""Per kernel, scalar and class of one family, the figures a closing note or a review asks
for, read from a campaign's results.json (never recomputed): the rates of false hits, false
misses (leaks included), wrong roots and no_convergence among the cases judged; the t error in
ULPs at p50, p99 and its maximum (from the tally's ULP histogram, whose log-linear bins hold
any quantile within 12.5%: a quantile is printed as the bin's upper end, "<=N"); the median of
the kernel's work counter (Newton steps, subdivision depth, triangles tested: tally counters
work.<n>), where it keeps one; and its time per ray (timings.kernels.ns_per_case). Then the
oracle per class: its mean, median and p99 time per case (timings.oracle; the quantiles are
a call's steady-clock time, the upper end of a bin within 12.5%) and, where the family's verdicts
say it, how many cases it left on the boundary at its width limit and how many unresolved at
its budget (results.json "oracle" limits).

Usage: /usr/bin/python3 bench/family_figures.py RESULTS.json FAMILY [--markdown]
(Debian's interpreter; only the standard library is needed.)
"""
import json
import sys


def ulp_bin_high(b):
    """The largest error in ULP bin b (src/rayrobust/verify/tally.cpp, ulp_bin)."""
    if b < 8:
        return b
    width = b >> 3
    low = (8 | (b & 7)) << (width - 4)
    return low + (1 << (width - 4)) - 1


def runs(runs_json):
    """A count_runs_json list, [[k, n_k, n_k+1, ...], ...], as {k: n}."""
    out = {}
    for run in runs_json or []:
        first = run[0]
        for i, n in enumerate(run[1:]):
            out[first + i] = n
    return out


def quantile(hist, q):
    total = sum(hist.values())
    if total == 0:
        return None
    target = q * total
    seen = 0
    for b in sorted(hist):
        seen += hist[b]
        if seen >= target:
            return b
    return max(hist)


def fmt_bin(b):
    if b is None:
        return "-"
    return str(b) if b < 8 else "<=%d" % ulp_bin_high(b)


def median_work(counters):
    work = {int(k[5:]): n for k, n in counters.items() if k.startswith("work.")}
    m = quantile(work, 0.5)
    return "-" if m is None else str(m)


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1]) as f:
        results = json.load(f)
    family = argv[2]
    kernels = {k["name"]: k for k in results["kernels"]}
    tallies = results["tallies"]
    ns = results.get("timings", {}).get("kernels", {}).get("ns_per_case", [])
    if ns and len(ns) != len(tallies):
        sys.stderr.write("family_figures: timings.kernels does not match the tallies\n")
        return 2
    rows = []
    for i, t in enumerate(tallies):
        k = kernels.get(t["kernel"])
        if k is None or k["family"] != family or t.get("policy", "none") != "none":
            continue
        o = t["outcomes"]
        judged = sum(o.values())
        if judged == 0:
            continue

        def rate(*names):
            return 100.0 * sum(o.get(n, 0) for n in names) / judged

        hist = runs(t.get("ulp_histogram"))
        rows.append([
            t["kernel"], t["scalar"], t["class"], str(judged),
            "%.2f" % rate("false_hit"), "%.2f" % rate("false_miss", "leak"),
            "%.2f" % rate("wrong_root"), "%.2f" % rate("no_convergence"),
            fmt_bin(quantile(hist, 0.5)), fmt_bin(quantile(hist, 0.99)),
            str(t.get("ulp_max", "-")), median_work(t.get("counters", {})),
            ("%.0f" % ns[i]) if ns else "-",
        ])
    if not rows:
        sys.stderr.write("family_figures: no tallies of family '%s' (policy none)\n" % family)
        return 2
    head = ["kernel", "scalar", "class", "cases", "false hit %", "false miss %",
            "wrong root %", "no conv. %", "t p50", "t p99", "t max", "work p50", "ns/ray"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        print("| " + " | ".join(r) + " |")

    timing = {(x["scalar"], x["class"]): x for x in
              results.get("timings", {}).get("oracle", []) if x.get("family") == family}
    print()
    print("| oracle: scalar | class | cases | mean us/case | p50 us | p99 us |"
          " boundary at the width limit | unresolved (budget) |")
    print("|---|---|---|---|---|---|---|---|")
    for x in results.get("oracle", []):
        if x.get("family") != family:
            continue
        t = timing.get((x["scalar"], x["class"]), {})
        limits = x.get("limits", {})
        us = lambda key: ("%.0f" % (t[key] / 1000)) if key in t else "-"
        print("| %s | %s | %d | %s | %s | %s | %s | %s |" % (
            x["scalar"], x["class"], x["cases"], us("ns_per_case"), us("ns_p50"),
            us("ns_p99"), limits.get("width", "-"), limits.get("budget", "-")))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
