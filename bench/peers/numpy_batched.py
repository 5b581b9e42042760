# SPDX-License-Identifier: GPL-3.0-or-later
"""Peer (b): the paper's study with a batched numpy recursion.

    python3 numpy_batched.py RESOLVED.json      (RESOLVED.json: python3 paper_study.py DIR OUT)

Prints {"peer", "runs": [{"study", "cases": [{"label", "K", ...}]}]} on stdout.

The discretisation is koopinv's (core/simulation.h): the exact exponential of the augmented
matrix [A h, B h, 0, G h; 0 0 1 0; 0 0 0 0; 0 0 0 0] (scipy.linalg.expm), first-order hold on u,
the process disturbance w held over each step, and the loop run on xi_k = x_k - Gr u_k:

    xi_(k+1) = Phi xi_k + (Phi Gr + Gz - Gr) u_k + Gw w_k,       C x_k = C xi_k + (C Gr) u_k

The fastest form found for numpy: every experiment of every case and repetition that shares the
plant and grid is a column of one state matrix (the paper's 756 identification experiments at
once, then the 5 tracking runs at once), so the Python loop runs once per grid point, not once
per experiment and grid point. A chunk of grid points is laid out as S[j] = [xi_j; u_j; w_j]
((n + 2) x m, inputs written for the whole chunk beforehand), and each step is one BLAS call,
S[j+1, :n] = [Phi, drive, Gw] S[j]. Outputs are read from the stored states at the recorded
grid points only.
"""

import sys

import numpy as np
import scipy.linalg

import paper_study as ps

CHUNK = 256  # grid points per chunk: (CHUNK + 1) x (n + 2) x m doubles, ~12 MB for m = 756


def discretise(case):
    A, B, C, G, _ = ps.plant_matrices(case)
    n, h = A.shape[0], case["step"]
    M = np.zeros((n + 3, n + 3))
    M[:n, :n], M[:n, n], M[:n, n + 2], M[n, n + 1] = A * h, B * h, G * h, 1.0
    E = scipy.linalg.expm(M)
    Phi, Gz, Gr, Gw = E[:n, :n], E[:n, n], E[:n, n + 1], E[:n, n + 2]
    step_matrix = np.column_stack([Phi, Phi @ Gr + (Gz - Gr), Gw])  # n x (n + 2)
    output_row = np.concatenate([C, [C @ Gr, 0.0]])                 # y = output_row . [xi; u; w]
    return step_matrix, output_row, Gr


def simulate(case, disc, inputs, last, aw, ah, hold, record, rng):
    """The m experiments whose inputs at grid points k0..k1-1 are inputs(k0, k1) ((k1 - k0) x m),
    from x0 over 0..last, with disturbance levels aw, ah (m each) drawn anew every `hold` steps.
    Returns the measured and the noise-free outputs at the grid indices `record`: R x m each."""
    step_matrix, output_row, Gr = disc
    n = step_matrix.shape[0]
    x0 = ps.plant_matrices(case)[4]
    m = aw.size
    chunk = CHUNK - CHUNK % hold if CHUNK >= hold else hold  # a whole number of draws per chunk
    S = np.zeros((chunk + 1, n + 2, m))
    record = np.asarray(record)
    clean = np.empty((record.size, m))
    noisy_w, noisy_h = bool(np.any(aw)), bool(np.any(ah))
    X = x0[:, None] - np.outer(Gr, inputs(0, 1)[0])  # xi_0 = x0 - Gr u_0
    k0 = 0
    while k0 <= last:
        k1 = min(k0 + chunk, last + 1)
        count = k1 - k0
        S[0, :n] = X
        U = inputs(k0, k1)
        S[:count, n] = U
        if noisy_w:  # w_k = a_w |u_k| xi_w, xi_w uniform on [-1, 1) held over `hold` steps
            xi = rng.random(((count + hold - 1) // hold, m))
            xi *= 2.0
            xi -= 1.0
            w = S[:count, n + 1]
            np.abs(U, out=w)
            w *= aw
            w *= xi if hold == 1 else np.repeat(xi, hold, axis=0)[:count]
        advances = count if k1 <= last else count - 1  # no step past the last grid index
        for j in range(advances):
            np.dot(step_matrix, S[j], out=S[j + 1, :n])
        at = (record >= k0) & (record < k1)
        if at.any():
            clean[at] = np.matmul(output_row, S[record[at] - k0])
        X = S[count, :n].copy() if k1 <= last else X
        k0 = k1
    measured = clean
    if noisy_h:  # h = a_h |C x| xi_h at the recorded points, xi_h held over `hold` steps
        draws = record // hold
        unique, where = np.unique(draws, return_inverse=True)
        xi = rng.uniform(-1.0, 1.0, (unique.size, m))[where]
        measured = clean + ah * np.abs(clean) * xi
    return measured, clean


def batch_key(case):
    return repr((case["plant"], case["r"], case["reference"], case["N"], case["dt_steps"], case["step"],
                 case["sample_steps"], case["horizon_steps"]))


def run(studies):
    rng = np.random.default_rng(studies[0]["seed"])
    cases = [(s, c) for s in studies for c in s["cases"]]
    groups = {}
    for sc in cases:
        groups.setdefault(batch_key(sc[1]), []).append(sc)
    results = {}
    for group in groups.values():
        case = group[0][1]
        disc = discretise(case)
        last = case["sample_steps"][-1]
        basis = ps.basis_on_grid(case, max(last, case["horizon_steps"]))
        p = basis.shape[0]
        basis_t = np.ascontiguousarray(basis.T)
        # Identification: one column per (case, repetition, experiment); noise-free repetitions
        # are all the same experiment, so one is simulated (as koopinv does).
        reps = [c["M"] if (c["id_noise"]["w"] or c["id_noise"]["h"]) else 1 for _, c in group]
        holds = {c["id_noise"]["hold_steps"] for _, c in group if c["id_noise"]["w"] or c["id_noise"]["h"]}
        if len(holds) > 1:
            raise ValueError("the batched peer needs one disturbance hold per batch")
        total = sum(reps)
        aw = np.concatenate([np.full(M * p, c["id_noise"]["w"]) for M, (_, c) in zip(reps, group)])
        ah = np.concatenate([np.full(M * p, c["id_noise"]["h"]) for M, (_, c) in zip(reps, group)])
        measured, _ = simulate(case, disc, lambda k0, k1: np.tile(basis_t[k0:k1], (1, total)), last, aw, ah,
                               holds.pop() if holds else 1, case["sample_steps"], rng)
        Od = ps.reference_on_grid(case, case["sample_steps"], 0)  # Eq. (27)
        fits, column = [], 0
        for M, (_, c) in zip(reps, group):
            block = measured[:, column:column + M * p]             # R x (M p)
            O = block.reshape(block.shape[0], M, p).mean(axis=1).T  # Eq. (32): p x R
            fits.append(ps.fit_operator(O, Od, c["rank_threshold"]))
            column += M * p
        # Tracking: one column per case, u = <K, Phi> (Eq. (9)).
        H = case["horizon_steps"]
        u = np.ascontiguousarray(np.array([K for K, _, _ in fits]) @ basis[:, :H + 1]).T  # (H + 1) x cases
        holds = {c["track_noise"]["hold_steps"] for _, c in group if c["track_noise"]["w"] or c["track_noise"]["h"]}
        if len(holds) > 1:
            raise ValueError("the batched peer needs one disturbance hold per batch")
        tw = np.array([c["track_noise"]["w"] for _, c in group])
        th = np.array([c["track_noise"]["h"] for _, c in group])
        y, y_clean = simulate(case, disc, lambda k0, k1: u[k0:k1], H, tw, th, holds.pop() if holds else 1,
                              np.arange(H + 1), rng)
        for q, (s, c) in enumerate(group):
            K, rank, sv = fits[q]
            results[(s["name"], c["label"])] = ps.case_result(
                c, K, rank, sv, ps.tracking_metrics(c, u[:, q], y[:, q], y_clean[:, q]))
    return [{"study": s["name"], "cases": [results[(s["name"], c["label"])] for c in s["cases"]]} for s in studies]


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: numpy_batched.py RESOLVED.json")
    ps.write_output("numpy-batched", run(ps.load(sys.argv[1])))
