#!/usr/bin/env python3
# Compares the runs of two koopinv databases, bit for bit: for every run (matched by study and
# seed) the resolved study and the status, and for every case (in position order) its stored
# columns, its metrics and its series. Floating-point columns are compared by their IEEE 754
# bits, not by value, and the BLOBs (K, singular values, series) byte for byte.
#
#   compare_runs.py EXPECTED.sqlite ACTUAL.sqlite
#
# Exits 0 when the runs are the same, 1 with the differences listed when they are not, 2 when
# a file cannot be read as a koopinv database.
# SPDX-License-Identifier: GPL-3.0-or-later
import sqlite3
import struct
import sys

# Every column of a case that a computation determines (not the ids of the rows).
CASE_COLUMNS = ("position", "label", "case_label", "reference", "overrides", "method",
                "design", "status", "experiments", "rank", "threshold", "lambda",
                "residual", "diverged_at", "K", "singular_values")


def exact(value):
    """A value as it can be compared bit for bit: floats by their bits, BLOBs as hex."""
    if isinstance(value, float):
        return "float64:" + struct.pack("<d", value).hex()
    if isinstance(value, bytes):
        return "blob:" + value.hex()
    return value


def shown(value):
    text = repr(value)
    return text if len(text) <= 70 else text[:67] + "..."


def read_runs(path):
    """{(study, seed): {"run": ..., "cases": [...]}} of the database at path."""
    try:
        db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        # A text that is not UTF-8 is a difference to show, not a failure to read.
        db.text_factory = lambda data: data.decode("utf-8", "surrogateescape")
        db.execute("SELECT count(*) FROM runs").fetchone()
    except sqlite3.Error as error:
        print(f"compare_runs: {path}: cannot read the runs: {error}", file=sys.stderr)
        sys.exit(2)
    runs = {}
    for run_id, study, seed, document, status in db.execute(
            "SELECT id, study, seed, study_document, status FROM runs ORDER BY study, seed, id"):
        key = (study, seed)
        if key in runs:
            print(f"compare_runs: {path}: two runs of study {study!r}, seed {seed}",
                  file=sys.stderr)
            sys.exit(2)
        cases = []
        columns = ", ".join(f'"{name}"' for name in CASE_COLUMNS)
        for row in db.execute(f"SELECT id, {columns} FROM cases WHERE run_id = ? "
                              "ORDER BY position, id", (run_id,)):
            case_id, values = row[0], row[1:]
            metrics = db.execute("SELECT name, value FROM metrics WHERE case_id = ? "
                                 "ORDER BY name", (case_id,)).fetchall()
            series = db.execute("SELECT name, count, data FROM series WHERE case_id = ? "
                                "ORDER BY name", (case_id,)).fetchall()
            cases.append({"columns": dict(zip(CASE_COLUMNS, values)),
                          "metrics": metrics, "series": series})
        runs[key] = {"study_document": document, "status": status, "cases": cases}
    db.close()
    return runs


def compare(expected, actual):
    """The differences between two sets of runs, as lines of text."""
    differences = []
    for key in sorted(set(expected) | set(actual), key=repr):
        name = f"run {key[0]!r} seed {key[1]}"
        if key not in actual:
            differences.append(f"{name}: missing from the second database")
            continue
        if key not in expected:
            differences.append(f"{name}: only in the second database")
            continue
        e, a = expected[key], actual[key]
        for field in ("study_document", "status"):
            if e[field] != a[field]:
                differences.append(f"{name}: {field} differs: {shown(e[field])} != "
                                   f"{shown(a[field])}")
        if len(e["cases"]) != len(a["cases"]):
            differences.append(f"{name}: {len(e['cases'])} cases != {len(a['cases'])}")
        for ec, ac in zip(e["cases"], a["cases"]):
            where = f"{name} case {ec['columns']['label']!r}"
            for column in CASE_COLUMNS:
                if exact(ec["columns"][column]) != exact(ac["columns"][column]):
                    differences.append(f"{where}: {column} differs: "
                                       f"{shown(ec['columns'][column])} != "
                                       f"{shown(ac['columns'][column])}")
            for table in ("metrics", "series"):
                erows = [tuple(exact(v) for v in row) for row in ec[table]]
                arows = [tuple(exact(v) for v in row) for row in ac[table]]
                if [r[0] for r in erows] != [r[0] for r in arows]:
                    differences.append(f"{where}: {table} names differ: "
                                       f"{[r[0] for r in erows]} != {[r[0] for r in arows]}")
                    continue
                for er, ar in zip(erows, arows):
                    if er != ar:
                        differences.append(f"{where}: {table} {er[0]!r} differs")
    return differences


def main():
    if len(sys.argv) != 3:
        print("usage: compare_runs.py EXPECTED.sqlite ACTUAL.sqlite", file=sys.stderr)
        return 2
    expected, actual = read_runs(sys.argv[1]), read_runs(sys.argv[2])
    if not expected:
        print(f"compare_runs: {sys.argv[1]}: no runs", file=sys.stderr)
        return 2
    differences = compare(expected, actual)
    for line in differences:
        print(line)
    if differences:
        print(f"compare_runs: {len(differences)} difference(s)")
        return 1
    cases = sum(len(run["cases"]) for run in expected.values())
    series = sum(len(case["series"]) for run in expected.values() for case in run["cases"])
    print(f"compare_runs: {len(expected)} run(s), {cases} case(s), {series} series: "
          "the same, bit for bit")
    return 0


if __name__ == "__main__":
    sys.exit(main())
