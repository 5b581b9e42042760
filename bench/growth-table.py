#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The cost-growth tables of docs/performance.md from koopinv-bench-growth's JSON output.

    build/bin/koopinv-bench-growth --benchmark_format=json --benchmark_repetitions=3 > growth.json
    python3 bench/growth-table.py growth.json [--doc docs/performance.md]

Prints markdown: the identification against the horizon, N, M and the plant's order n (1 and 2
threads), and the tracking against the horizon, N and n. A row's time is the median over the
benchmark's repetitions (its "median" aggregate, or the median of its runs). The per-step columns
divide the 1-thread CPU time (the work, which a loaded machine inflates less than the wall time)
by experiments x M x grid points, and that by n^2; the speed-up is the 1-thread wall time over the
2-thread wall time. With --doc the tables replace the block between the growth markers of that
file. Standard library only.
"""

import argparse
import json
import statistics
import sys

BEGIN, END = "<!-- growth:begin -->", "<!-- growth:end -->"
BASE = {"T": 100, "N": 20, "M": 1, "random_n": 0}  # the paper's settings, from which each sweep varies one


def rows_of(document):
    """{(family, args tuple): {"real": ms, "cpu": ms, counters...}} with args as a dict."""
    runs = {}
    aggregates = {}
    for b in document["benchmarks"]:
        if b.get("error_occurred"):
            raise SystemExit(f"growth-table: {b['name']} failed: {b.get('error_message', '')}")
        name = b.get("run_name", b["name"])
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
        entry = dict(b, real=b["real_time"] * scale, cpu=b["cpu_time"] * scale)
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                aggregates[name] = entry
        else:
            runs.setdefault(name, []).append(entry)
    out = {}
    for name, entries in runs.items():
        row = aggregates.get(name) or dict(entries[0], real=statistics.median(e["real"] for e in entries),
                                           cpu=statistics.median(e["cpu"] for e in entries))
        parts = name.split("/")
        args = {k: int(v) for k, v in (p.split(":", 1) for p in parts[1:] if ":" in p)}
        row["args"] = args
        row["repetitions_run"] = len(entries)
        out[(parts[0], tuple(sorted(args.items())))] = row
    return out


def sweeps(rows, family, with_threads):
    """[(title, swept key, [(one-thread row, two-thread row or None)])] for one family."""
    mine = [r for (f, _), r in rows.items() if f == family and r["args"].get("threads", 1) == 1]
    def partner(row):
        if not with_threads:
            return None
        key = tuple(sorted(dict(row["args"], threads=2).items()))
        return rows.get((family, key))
    out = []
    for key, title in (("T", "horizon"), ("N", "N"), ("M", "repetitions M"), ("random_n", "plant order n")):
        chosen = [r for r in mine if all(r["args"].get(k, v) == v for k, v in BASE.items() if k != key)]
        if key == "random_n":
            chosen = [r for r in chosen if r["args"]["random_n"] > 0]
        if len(chosen) < 2:
            continue
        chosen.sort(key=lambda r: r["args"][key])
        out.append((title, key, [(r, partner(r)) for r in chosen]))
    return out


def per_step(row):
    return row["cpu"] * 1e6 / row["experiment_steps"]  # ns per experiment and grid point


def fit_quadratic(points):
    """a, b of ns = a + b n^2 minimising the relative residuals (modified Gram-Schmidt on the two
    weighted columns), and the largest relative residual."""
    w = [1.0 / y for _, y in points]
    c1 = [wi for wi in w]
    c2 = [wi * n * n for (n, _), wi in zip(points, w)]
    rhs = [1.0 for _ in points]
    n1 = sum(v * v for v in c1) ** 0.5
    q1 = [v / n1 for v in c1]
    r12 = sum(a * b for a, b in zip(q1, c2))
    c2 = [b - r12 * a for a, b in zip(q1, c2)]
    n2 = sum(v * v for v in c2) ** 0.5
    q2 = [v / n2 for v in c2]
    z1, z2 = sum(a * b for a, b in zip(q1, rhs)), sum(a * b for a, b in zip(q2, rhs))
    b = z2 / n2
    a = (z1 - r12 * b) / n1
    worst = max(abs(a + b * n * n - y) / y for n, y in points)
    return a, b, worst


def identification_table(rows):
    lines = ["| sweep | grid points | N (experiments) | M | n | experiment-steps | 1 thread: wall | CPU | "
             "ns / exp-step | ns / (exp-step n^2) | 2 threads: wall | speed-up |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    order_points = []
    for title, key, pairs in sweeps(rows, "identification", True):
        for one, two in pairs:
            n = int(one["n"])
            ns = per_step(one)
            if key == "random_n":
                order_points.append((n, ns))
            label = title + (" (random plant)" if one["random_plant"] and key != "random_n" else "")
            lines.append(
                f"| {label} | {int(one['grid_points']):,} | {int(one['N'])} ({int(one['experiments'])}) | "
                f"{int(one['repetitions'])} | {n} | {one['experiment_steps'] / 1e6:.2f} M | {one['real']:.2f} ms | "
                f"{one['cpu']:.2f} ms | {ns:.2f} | {ns / (n * n):.3f} | "
                + (f"{two['real']:.2f} ms | {one['real'] / two['real']:.2f} |" if two else "- | - |"))
    return lines, order_points


def tracking_table(rows):
    lines = ["| sweep | grid points | N | n | wall | CPU | ns / step | ns / (step n^2) |",
             "|---|---|---|---|---|---|---|---|"]
    for title, _, pairs in sweeps(rows, "tracking", False):
        for one, _ in pairs:
            n = int(one["n"])
            ns = per_step(one)
            lines.append(f"| {title} | {int(one['grid_points']):,} | {int(one['N'])} | {n} | {one['real']:.2f} ms | "
                         f"{one['cpu']:.2f} ms | {ns:.1f} | {ns / (n * n):.2f} |")
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("json", help="koopinv-bench-growth --benchmark_format=json output ('-': stdin)")
    parser.add_argument("--doc", help="also write the tables between the growth markers of this file")
    args = parser.parse_args()
    with (sys.stdin if args.json == "-" else open(args.json, encoding="utf-8")) as f:
        document = json.load(f)
    rows = rows_of(document)
    if not rows:
        raise SystemExit("growth-table: no benchmark rows in the input")
    c = document.get("context", {})
    reps = sorted({r["repetitions_run"] for r in rows.values()})
    load = c.get("load_avg") or []
    lines = [f"Measured {c.get('date', '?')} on {c.get('host_name', '?')} ({c.get('num_cpus', '?')} CPUs at "
             f"{c.get('mhz_per_cpu', '?')} MHz; load average {', '.join(f'{v:.1f}' for v in load) or '?'} at the "
             f"start), medians of {', '.join(map(str, reps))} repetition(s) per row.", "",
             "Identification (the experiments and the fit of Eq. (29)):", ""]
    table, order_points = identification_table(rows)
    lines += table
    if len(order_points) >= 3:
        a, b, worst = fit_quadratic(order_points)
        lines += ["", f"Over the order sweep, ns per experiment-step ~ {a:.2f} + {b:.4f} n^2 (1 thread; the largest "
                  f"relative deviation of a row from the fit: {100 * worst:.0f}%)."]
    lines += ["", "Tracking (u = <K, Phi> on the grid, Eq. (9), and the one tracking experiment):", ""]
    lines += tracking_table(rows)
    print("\n".join(lines))
    if args.doc:
        with open(args.doc, encoding="utf-8") as f:
            text = f.read()
        if BEGIN not in text or END not in text:
            raise SystemExit(f"growth-table: {args.doc} has no {BEGIN} ... {END} block to replace")
        head, rest = text.split(BEGIN, 1)
        tail = rest.split(END, 1)[1]
        with open(args.doc, "w", encoding="utf-8") as f:
            f.write(head + BEGIN + "\n" + "\n".join(lines) + "\n" + END + tail)


if __name__ == "__main__":
    main()
