# SPDX-License-Identifier: GPL-3.0-or-later
"""koopinv against its peers on the paper's study, as whole processes, side by side.

    python3 bench/peers/run.py [--koopinv build/bin/koopinv] [--rounds 7] [--doc docs/performance.md]

(`make bench-peers` installs the peers' Debian packages, builds koopinv and runs this.)

Every implementation computes what `koopinv run paper --no-store --no-report` computes: the
three paper studies (5 cases; 18 repetitions of the 42 per-basis experiments of 10,001 steps,
K by Eq. (29), and 5 tracking runs of 10,001 steps):

    (a) scipy-lsim     Python, scipy.signal.lsim, one call per experiment   (scipy_lsim.py)
    (b) numpy-batched  Python, the exact discrete recursion on all experiments at once (numpy_batched.py)
    (c) octave-lsim    GNU Octave, control package, one lsim call per repetition (octave_lsim.m)
    (d) koopinv        koopinv run paper --no-store --no-report (its default threads: the cores)
    (d1) koopinv -t 1  the same with --threads 1: every peer runs on one core

First a check round: koopinv's K comes from `koopinv run paper --no-store --no-report --json`
and every peer's K of each noise-free case must agree with it within 1e-9 relative (max |dK| /
max |K|); a peer that disagrees stops the benchmark with exit code 1. The check is repeated on
every timed run. Then `--rounds` rounds, each running the five commands, and the start-up
alone of each runtime (python3 with each Python peer's imports, octave-cli loading the control
package, koopinv --version), once in an order rotated by one per round, so that a slow spell of
the machine is spread over all of them. Times are wall-clock of the whole process (start-up,
reading the study, computing, printing) and its CPU time (user + system, from the kernel's
accounting of the child).
"""

import argparse
import datetime
import json
import os
import platform
import resource
import shlex
import signal
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TOLERANCE = 1e-9
BEGIN, END = "<!-- bench-peers:begin -->", "<!-- bench-peers:end -->"


class Failure(Exception):
    pass


def run_process(command):
    """Runs `command`; returns (stdout, wall seconds, CPU seconds)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, check=False,
                          env=dict(os.environ, PYTHONDONTWRITEBYTECODE="1"))  # nothing written into bench/
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise Failure(f"{shlex.join(command)} exited with {done.returncode}:\n{done.stderr.strip()}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return done.stdout, wall, cpu


def results_of(text, who):
    """{(study, case label): case object} of a koopinv --json document or a peer's output."""
    try:
        document = json.loads(text)
    except json.JSONDecodeError as e:
        raise Failure(f"{who}: its output is not JSON ({e})") from e
    out = {}
    for run in document["runs"]:
        cases = run["cases"] if isinstance(run["cases"], list) else [run["cases"]]
        for case in cases:
            out[(run["study"], case["label"])] = case
    return out


def relative_difference(K, reference):
    scale = max(abs(v) for v in reference)
    return max(abs(a - b) for a, b in zip(K, reference)) / scale


def compare(who, peer, reference, noise_free):
    """The largest relative difference of K over the noise-free cases; Failure beyond 1e-9."""
    if set(peer) != set(reference):
        raise Failure(f"{who}: computed the cases {sorted(peer)}, koopinv {sorted(reference)}")
    worst = 0.0
    for key in noise_free:
        K, R = peer[key]["K"], reference[key]["K"]
        K = K if isinstance(K, list) else [K]
        if len(K) != len(R):
            raise Failure(f"{who}: K of {key[0]} / {key[1]} has {len(K)} entries, koopinv's {len(R)}")
        d = relative_difference(K, R)
        if not d <= TOLERANCE:
            raise Failure(f"{who}: K of {key[0]} / {key[1]} differs from koopinv's by {d:.3g} relative "
                          f"(tolerance {TOLERANCE:g}): the peer does not compute the same study")
        worst = max(worst, d)
    return worst


def machine():
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            names = [line.split(":", 1)[1].strip() for line in f if line.startswith("model name")]
        if names:
            cpu = names[0]
    except OSError:
        pass
    return f"{platform.node()}, {os.cpu_count()} cores ({cpu}), {platform.system()} {platform.release()}"


def versions(python, octave, koopinv):
    def first_line(command):
        try:
            done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, check=False)
            return done.stdout.strip().splitlines()[0] if done.stdout.strip() else "?"
        except OSError:
            return "?"
    py = first_line([python, "-c", "import sys, numpy, scipy; print(sys.version.split()[0], numpy.__version__, scipy.__version__)"])
    oc = first_line([octave, "--norc", "-q", "--eval",
                     "v = pkg('list', 'control'); printf('%s %s\\n', version(), v{1}.version)"])
    return f"{first_line([koopinv, '--version'])}; Python, numpy, scipy {py}; Octave, control {oc}"


DESCRIPTIONS = {
    "scipy-lsim": "Python, scipy.signal.lsim, one call per experiment (756 identification experiments, 5 tracking runs)",
    "numpy-batched": "Python, numpy: the exact discrete recursion, all 756 identification experiments as the "
                     "columns of one state matrix, then the 5 tracking runs likewise",
    "octave-lsim": "GNU Octave, control package: one lsim call per repetition (18) on the block-diagonal "
                   "system of its 42 experiments, one per tracking run",
    "koopinv": "`koopinv run paper --no-store --no-report`, its default threads (one per core)",
    "koopinv --threads 1": "the same on one thread, as every peer runs",
}


def disturbed_table(names, outputs, reference, noise_free):
    """max_abs_error of the tracking of each disturbed case: koopinv's and each peer's last run."""
    keys = [k for k in reference if k not in noise_free]
    shown = [n for n in names if n in outputs]
    lines = ["| disturbed case: tracking max_abs_error | koopinv | " + " | ".join(shown) + " |",
             "|---|---|" + "---|" * len(shown)]
    for key in keys:
        def error(case):
            m = case.get("metrics")
            return f"{m['max_abs_error']:.2e}" if isinstance(m, dict) else "diverged"
        lines.append(f"| {key[0]} / {key[1]} | {error(reference[key])} | " +
                     " | ".join(error(outputs[n][key]) for n in shown) + " |")
    return lines


def table(names, walls, cpus, checks, rounds, header):
    k = "koopinv"
    med = {n: statistics.median(walls[n]) for n in names}
    low = {n: min(walls[n]) for n in names}
    cmed = {n: statistics.median(cpus[n]) for n in names}
    lines = header + [
        "",
        "| implementation | median wall | min wall | max wall | median CPU | x koopinv (median wall) | x koopinv (min wall) | x koopinv (median CPU) | noise-free K vs koopinv |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for n in names:
        check = "the reference" if n == k else (f"{checks[n]:.1e}" if n in checks else "same binary")
        lines.append(f"| {n} | {med[n]:.3f} s | {low[n]:.3f} s | {max(walls[n]):.3f} s | {cmed[n]:.3f} s | "
                     f"{med[n] / med[k]:.2f} | {low[n] / low[k]:.2f} | {cmed[n] / cmed[k]:.2f} | {check} |")
    lines += [
        "",
        f"{rounds} rounds, each running every command once in an order rotated by one per round; wall and "
        "CPU (user + system) time of the whole process, start-up and printing included. \"x koopinv\" is "
        "the peer's time over koopinv's (median over median, min over min); on a loaded machine the CPU "
        "times are the steadier figure, wall times wait for a core. The noise-free K (paper-nominal) "
        "of every timed run agreed with koopinv's within 1e-9 relative (max |dK| / max |K|; the column "
        "gives the largest difference seen). The disturbed cases (paper-disturbed, paper-monte-carlo) "
        "are not compared number for number: the peers do not replay koopinv's random streams (and the "
        "lsim peers interpolate w linearly where koopinv holds it over each step); each draws its own "
        "variates, uniform on [-1, 1) as koopinv's, one per experiment and step for w and one per "
        "reading for h, the same sizes and count: the same work, other numbers.",
        "",
    ] + [f"- {n}: {DESCRIPTIONS[n]}." for n in names]
    return lines


def update_doc(path, lines):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    if BEGIN not in text or END not in text:
        raise Failure(f"{path}: no {BEGIN} ... {END} block to replace")
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    with open(path, "w", encoding="utf-8") as f:
        f.write(head + BEGIN + "\n" + "\n".join(lines) + "\n" + END + tail)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--koopinv", default=os.path.join(ROOT, "build", "bin", "koopinv"))
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--studies", default=os.path.join(ROOT, "assets", "studies"))
    parser.add_argument("--python", default="/usr/bin/python3", help="the Python with Debian's numpy and scipy")
    parser.add_argument("--octave", default="octave-cli")
    parser.add_argument("--peers", default="scipy-lsim,numpy-batched,octave-lsim",
                        help="the peers to run, comma-separated (default: all three)")
    parser.add_argument("--doc", help="also write the table between the bench-peers markers of this file")
    args = parser.parse_args()
    if args.rounds < 1:
        parser.error("--rounds: expected at least 1")
    koopinv = os.path.abspath(args.koopinv)
    if not os.access(koopinv, os.X_OK):
        raise Failure(f"{koopinv}: no koopinv binary (build it, or pass --koopinv)")

    with tempfile.TemporaryDirectory(prefix="koopinv-peers-") as tmp:
        spec = os.path.join(tmp, "paper.json")
        run_process([args.python, os.path.join(HERE, "paper_study.py"), args.studies, spec])
        with open(spec, encoding="utf-8") as f:
            studies = json.load(f)
        noise_free = [(s["name"], c["label"]) for s in studies for c in s["cases"]
                      if not any(c[d]["w"] or c[d]["h"] for d in ("id_noise", "track_noise"))]
        if not noise_free:
            raise Failure("the study has no noise-free case to check the peers' K on")

        commands = {
            "scipy-lsim": [args.python, os.path.join(HERE, "scipy_lsim.py"), spec],
            "numpy-batched": [args.python, os.path.join(HERE, "numpy_batched.py"), spec],
            "octave-lsim": [args.octave, "--norc", "-q", os.path.join(HERE, "octave_lsim.m"), spec],
            "koopinv": [koopinv, "run", "paper", "--no-store", "--no-report"],
            "koopinv --threads 1": [koopinv, "run", "paper", "--no-store", "--no-report", "--threads", "1"],
        }
        peers = [p for p in args.peers.split(",") if p]
        unknown = [p for p in peers if p not in commands or p.startswith("koopinv")]
        if unknown or not peers:
            raise Failure(f"--peers: expected some of scipy-lsim, numpy-batched, octave-lsim, got '{args.peers}'")
        names = [n for n in commands if n in peers or n.startswith("koopinv")]
        # The start-up of each runtime alone, timed in the same rounds: what a run pays before it
        # computes anything.
        startups = {
            "python3, the imports of scipy-lsim": [args.python, "-c", "import numpy, scipy.signal"],
            "python3, the imports of numpy-batched": [args.python, "-c", "import numpy, scipy.linalg"],
            "octave-cli, pkg load control": [args.octave, "--norc", "-q", "--eval", "pkg load control"],
            "koopinv --version": [koopinv, "--version"],
        }
        for peer, startup in (("scipy-lsim", "python3, the imports of scipy-lsim"),
                              ("numpy-batched", "python3, the imports of numpy-batched"),
                              ("octave-lsim", "octave-cli, pkg load control")):
            if peer not in peers:
                del startups[startup]
        commands.update(startups)
        timed = names + list(startups)
        reference = results_of(run_process(commands["koopinv"] + ["--json"])[0], "koopinv")

        print("check round (not timed): every peer's noise-free K against koopinv's", flush=True)
        checks = {}
        for n in peers:
            out, wall, _ = run_process(commands[n])
            checks[n] = compare(n, results_of(out, n), reference, noise_free)
            print(f"  {n}: K agrees within {checks[n]:.1e} relative ({wall:.2f} s)", flush=True)

        outputs = {}
        walls = {n: [] for n in timed}
        cpus = {n: [] for n in timed}
        load_before = os.getloadavg()
        started = datetime.datetime.now().astimezone()
        for r in range(args.rounds):
            order = timed[r % len(timed):] + timed[:r % len(timed)]
            shown = []
            for n in order:
                out, wall, cpu = run_process(commands[n])
                if n in peers:
                    outputs[n] = results_of(out, n)
                    checks[n] = max(checks[n], compare(n, outputs[n], reference, noise_free))
                walls[n].append(wall)
                cpus[n].append(cpu)
                shown.append(f"{n} {wall:.2f} s")
            print(f"round {r + 1}/{args.rounds}: " + ", ".join(shown), flush=True)
        load_after = os.getloadavg()

    header = [
        f"Measured {started:%Y-%m-%d %H:%M %Z} on {machine()}; load average {load_before[0]:.1f} before, "
        f"{load_after[0]:.1f} after (1 minute).",
        f"{versions(args.python, args.octave, koopinv)}.",
        f"Command: `{shlex.join(['python3', 'bench/peers/run.py'] + sys.argv[1:])}` (`make bench-peers` runs it "
        "with `--koopinv build/bin/koopinv`).",
    ]
    lines = table(names, walls, cpus, checks, args.rounds, header)
    lines += ["", "Start-up alone, timed in the same rounds (what each process above pays before it computes):", "",
              "| start-up | median wall | min wall | median CPU |", "|---|---|---|---|"]
    lines += [f"| {n} | {statistics.median(walls[n]):.3f} s | {min(walls[n]):.3f} s | {statistics.median(cpus[n]):.3f} s |"
              for n in startups]
    lines += ["", "The disturbed cases side by side, each peer with its own variates (its last timed run):", ""]
    lines += disturbed_table(names, outputs, reference, noise_free)
    print()
    print("\n".join(lines))
    if args.doc:
        update_doc(args.doc, lines)
        print(f"\n(written to {args.doc})")


if __name__ == "__main__":
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # the temporary directory is removed
    try:
        main()
    except Failure as failure:
        print(f"bench-peers: FAILED: {failure}", file=sys.stderr)
        sys.exit(1)
