# SPDX-License-Identifier: GPL-3.0-or-later
"""The paper's study as the peers compute it: what is shared by every peer but the simulation.

The study files are koopinv's own (assets/studies/paper-*.json); `resolve` merges each case into
its study and turns times into grid indices, as koopinv's study reader does, for the features the
paper studies use (a state-space plant, a sine, the per-basis design, Eq. (29) without
regularisation, foh on both sides); anything else is refused, so a peer never silently computes
another study. `python3 paper_study.py STUDIES_DIR OUT.json` writes the resolved studies for the
Octave peer; the Python peers import this module.

    for each case:                                    (M = identification.repetitions)
        Phi_i(t_k)   the 2N + r basis functions of Eq. (9) on the grid, i = 0..2N+r-1
        O            the mean over M repetitions of y_i(t_j), the experiment driven by Phi_i
        K            = U_k S_k^-1 V_k^T O_d^T        Eq. (29), k = #{s_i > tau s_1}
        u_k          = <K, Phi(t_k)>, applied from x0 over the horizon, and the error metrics

Disturbances (core/simulation.h): w_k = a_w |u_k| xi_w enters through G, held over the step;
h_k = a_h |C x_k| xi_h is added to the output; xi uniform on [-1, 1), drawn anew every `hold`.
The peers do not replay koopinv's streams; they draw their own variates of the same
distribution and count (numpy's default generator, seeded with the study's seed).
"""

import json
import math
import os
import sys

import numpy as np

PAPER = ["paper-nominal", "paper-disturbed", "paper-monte-carlo"]  # koopinv's alias `paper`


def _merge(base, override):
    out = dict(base)
    for key, value in override.items():
        out[key] = _merge(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def _steps(seconds, step, field):
    q = seconds / step
    n = round(q)
    if abs(q - n) > 1e-9 * max(1.0, abs(q)):
        raise ValueError(f"{field}: {seconds} is not a whole number of steps of {step}")
    return int(n)


def _noise(spec, step, field):
    if not spec:
        return {"w": 0.0, "h": 0.0, "hold_steps": 1}
    return {"w": float(spec.get("w", 0.0)), "h": float(spec.get("h", 0.0)),
            "hold_steps": _steps(float(spec.get("hold", 0.01)), step, field + ".hold")}


def _refuse(case, label, path, allowed):
    node = case
    for key in path[:-1]:
        node = node.get(key, {})
    value = node.get(path[-1], allowed)
    if value != allowed:
        raise ValueError(f"case '{label}': {'.'.join(path)} = {value!r}; the peers compute only {allowed!r}")


def resolve_case(study, case):
    spec = _merge({k: v for k, v in study.items() if k not in ("cases", "report", "name", "description")}, case)
    label = case["label"]
    for path, allowed in ((("method",), "koopman"), (("simulation", "identify_with"), "foh"),
                          (("simulation", "track_with"), "foh"), (("reference", "kind"), "sine"),
                          (("identification", "design"), "per-basis")):
        _refuse(spec, label, path, allowed)
    for path in (("identification", "reference"), ("identification", "regularisation"),
                 ("tracking", "references"), ("plant", "numerator")):
        if path[1] in spec.get(path[0], {}):
            raise ValueError(f"case '{label}': {'.'.join(path)} is not computed by the peers")
    plant = spec["plant"]
    n = len(plant["A"])
    step = float(spec.get("simulation", {}).get("step", 0.01))
    ident, track = spec["identification"], spec["tracking"]
    samples = ident["samples"]
    window = track.get("window", [samples["first"], track["horizon"]])
    horizon = _steps(float(track["horizon"]), step, "tracking.horizon")
    return {
        "label": label,
        "plant": {"A": plant["A"], "B": plant["B"], "C": plant["C"],
                  "G": plant.get("G", [0.0] * n), "x0": plant.get("x0", [0.0] * n)},
        "r": int(spec["relative_degree"]),
        "reference": {"amplitude": float(spec["reference"]["amplitude"]),
                      "frequency": float(spec["reference"]["frequency"]),
                      "phase": float(spec["reference"].get("phase", 0.0))},
        "N": int(spec["operator"]["N"]),
        "dt_steps": _steps(float(spec["operator"]["dt"]), step, "operator.dt"),
        "step": step,
        "sample_steps": [_steps(samples["first"] + j * samples["step"], step, "identification.samples")
                         for j in range(int(samples["count"]))],
        "M": int(ident.get("repetitions", 1)),
        "id_noise": _noise(ident.get("disturbance"), step, "identification.disturbance"),
        "rank_threshold": float(ident.get("rank_threshold", 1e-8)),
        "horizon_steps": horizon,
        "divergence_bound": float(track.get("divergence_bound", 1e6)),
        "track_noise": _noise(track.get("disturbance"), step, "tracking.disturbance"),
        # The metrics' window on the grid, as core/study.cpp's windowIndex rounds it.
        "window_steps": [int(math.ceil(window[0] / step - 1e-9 * max(1.0, window[0] / step))),
                         min(horizon, int(math.floor(window[1] / step + 1e-9 * max(1.0, window[1] / step))))],
    }


def resolve(studies_dir, names=PAPER):
    """The studies `names` of `studies_dir`, each {name, seed, cases: [resolved case]}."""
    out = []
    for name in names:
        with open(os.path.join(studies_dir, name + ".json"), encoding="utf-8") as f:
            study = json.load(f)
        cases = study.get("cases", [{"label": "default"}])
        out.append({"name": study["name"], "seed": int(study.get("seed", 1)),
                    "cases": [resolve_case(study, c) for c in cases]})
    return out


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def plant_matrices(case):
    p = case["plant"]
    return (np.array(p["A"], dtype=float), np.array(p["B"], dtype=float), np.array(p["C"], dtype=float),
            np.array(p["G"], dtype=float), np.array(p["x0"], dtype=float))


def reference_on_grid(case, ks, order):
    """y_d^(order)(k step) for the grid indices ks: a sin(w t + p + order pi/2) w^order."""
    ref = case["reference"]
    a, w, p = ref["amplitude"], ref["frequency"], ref["phase"]
    t = np.asarray(ks, dtype=float) * case["step"]
    return a * w ** order * np.sin(w * t + p + order * math.pi / 2)


def basis_on_grid(case, last):
    """Phi of Eq. (9) at k = 0..last: (2N + r) x (last + 1), advances first (entry i < 2N is
    y_d(t_k - d_i dt), d_i = i - N + 1; then the derivatives 1..r)."""
    N, s, r = case["N"], case["dt_steps"], case["r"]
    k = np.arange(last + 1)
    rows = [reference_on_grid(case, k - (i - N + 1) * s, 0) for i in range(2 * N)]
    rows += [reference_on_grid(case, k, order) for order in range(1, r + 1)]
    return np.array(rows)


def fit_operator(O, Od, tau):
    """Eq. (29) by the truncated SVD of O: K = U_k S_k^-1 V_k^T O_d^T."""
    U, s, Vt = np.linalg.svd(O, full_matrices=False)
    k = int(np.sum(s > tau * s[0])) if s[0] > 0 else 0
    K = U[:, :k] @ ((Vt[:k] @ Od) / s[:k])
    return K, k, s


def tracking_metrics(case, u, y, y_clean):
    """The metrics of core/tracking.h from the series on the grid 0..horizon; divergence first."""
    H = case["horizon_steps"]
    yd = reference_on_grid(case, np.arange(H + 1), 0)
    bound = case["divergence_bound"] * (np.max(np.abs(yd)) or 1.0)
    bad = ~np.isfinite(y) | ~np.isfinite(u) | (np.abs(u) > bound) | (np.abs(y) > bound)
    if bad.any():
        return {"diverged_at": float(np.argmax(bad)) * case["step"], "metrics": None}
    a, b = case["window_steps"]
    e, c = y[a:b + 1] - yd[a:b + 1], y_clean[a:b + 1] - yd[a:b + 1]
    inside = [k for k in case["sample_steps"] if a <= k <= b]
    return {"diverged_at": None, "metrics": {
        "max_abs_error": float(np.max(np.abs(e))), "rms_error": float(np.sqrt(np.mean(e * e))),
        "clean_max_abs_error": float(np.max(np.abs(c))), "clean_rms_error": float(np.sqrt(np.mean(c * c))),
        "sample_max_abs_error": float(np.max(np.abs(y[inside] - yd[inside]))) if inside else None}}


def case_result(case, K, rank, s, tracking):
    return {"label": case["label"], "K": [float(v) for v in K], "rank": rank,
            "singular_values": [float(v) for v in s], **tracking}


def write_output(peer, runs):
    json.dump({"peer": peer, "runs": runs}, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: paper_study.py STUDIES_DIR OUT.json")
    with open(sys.argv[2], "w", encoding="utf-8") as f:
        json.dump(resolve(sys.argv[1]), f)
