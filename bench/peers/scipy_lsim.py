# SPDX-License-Identifier: GPL-3.0-or-later
"""Peer (a): the paper's study with scipy.signal.lsim, one call per experiment, as a user writes it.

    python3 scipy_lsim.py RESOLVED.json      (RESOLVED.json: python3 paper_study.py DIR OUT)

Prints {"peer", "runs": [{"study", "cases": [{"label", "K", ...}]}]} on stdout.

lsim(sys, U, T) with its default interp=True is the first-order hold, discretised exactly by the
exponential of an augmented matrix (scipy computes it in every call, then steps the state in a
Python loop over the grid). Noise-free experiments simulate (A, B, C, 0); disturbed ones
simulate (A, [B G], C, 0) with the inputs [u, w], w_k = a_w |u_k| xi_w: lsim interpolates w
linearly between grid points, where koopinv holds it over each step (the same work; the
disturbed numbers differ anyway, their variates being the peer's own).
"""

import sys

import numpy as np
from scipy import signal

import paper_study as ps


def experiment(systems, u, t, noise, rng, record):
    """One experiment: the input u on the grid t, its output y = C x + h at the grid indices
    `record` (measured, noise-free)."""
    hold = noise["hold_steps"]
    if noise["w"]:
        xi = np.repeat(rng.uniform(-1.0, 1.0, (u.size + hold - 1) // hold), hold)[:u.size]
        _, y, _ = signal.lsim(systems[1], np.column_stack([u, noise["w"] * np.abs(u) * xi]), t)
    else:
        _, y, _ = signal.lsim(systems[0], u, t)
    clean = y[record]
    if not noise["h"]:
        return clean, clean
    draws = record // hold
    unique, where = np.unique(draws, return_inverse=True)
    return clean + noise["h"] * np.abs(clean) * rng.uniform(-1.0, 1.0, unique.size)[where], clean


def run_case(case, rng):
    A, B, C, G, x0 = ps.plant_matrices(case)
    if np.any(x0):
        raise ValueError("the lsim peer starts every experiment from x0 = 0")
    systems = (signal.StateSpace(A, B[:, None], C[None, :], np.zeros((1, 1))),
               signal.StateSpace(A, np.column_stack([B, G]), C[None, :], np.zeros((1, 2))))
    last, H = case["sample_steps"][-1], case["horizon_steps"]
    basis = ps.basis_on_grid(case, max(last, H))
    t = np.arange(last + 1) * case["step"]
    record = np.array(case["sample_steps"])
    noise = case["id_noise"]
    reps = case["M"] if (noise["w"] or noise["h"]) else 1  # noise-free repetitions are all the same
    O = np.zeros((basis.shape[0], record.size))
    for _ in range(reps):
        for i in range(basis.shape[0]):  # Eq. (25): the experiment driven by phi_i
            O[i] += experiment(systems, basis[i, :last + 1], t, noise, rng, record)[0]
    O /= reps  # Eq. (32)
    K, rank, s = ps.fit_operator(O, ps.reference_on_grid(case, case["sample_steps"], 0), case["rank_threshold"])
    u = K @ basis[:, :H + 1]  # Eq. (9)
    y, y_clean = experiment(systems, u, np.arange(H + 1) * case["step"], case["track_noise"], rng, np.arange(H + 1))
    return ps.case_result(case, K, rank, s, ps.tracking_metrics(case, u, y, y_clean))


def run(studies):
    rng = np.random.default_rng(studies[0]["seed"])
    return [{"study": s["name"], "cases": [run_case(c, rng) for c in s["cases"]]} for s in studies]


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: scipy_lsim.py RESOLVED.json")
    ps.write_output("scipy-lsim", run(ps.load(sys.argv[1])))
