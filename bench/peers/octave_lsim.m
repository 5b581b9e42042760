## SPDX-License-Identifier: GPL-3.0-or-later
## Peer (c): the paper's study in GNU Octave with the control package's lsim, written as a
## MATLAB user writes it fast.
##
##     octave-cli --norc -q octave_lsim.m RESOLVED.json    (RESOLVED.json: python3 paper_study.py DIR OUT)
##
## Prints {"peer", "runs": [{"study", "cases": [{"label", "K", ...}]}]} on stdout.
##
## lsim (sys, u, t) discretises a continuous system with c2d (..., "foh"), the exact exponential
## of an augmented matrix, and then steps the state in an interpreted loop over the grid, one
## matrix-vector product per grid point. The form used, one lsim call per repetition: the 2N + r
## experiments of a repetition as one block-diagonal system, kron (eye (p), A) with one input
## (and one output) per experiment, so the interpreted loop runs once per grid point instead of
## once per experiment and grid point. Measured here on one repetition of the paper's study
## (p = 42, n = 4, 10,001 grid points, Octave 7.3, control 3.4.0): one call on the 168-state block
## system took 0.49 s of CPU, 42 calls on the 4-state plant 3.6 s (the loop's overhead is paid per
## experiment); blocks of 14, 21, 42 and 84 experiments cost 12.9, 10.1, 11.6 and 18.5 ms per
## experiment (the dense 4p x 4p product grows as p^2), so a repetition per call is kept, the
## form a MATLAB user reaches for. lsim's multi-input form on
## the plant itself (one system, 42 inputs) would add the 42 responses into one output, so it
## cannot stand for the experiments. Disturbed experiments get a second input per experiment,
## w_k = a_w |u_k| xi_w entering through G; lsim interpolates it linearly between grid points
## where koopinv holds it over each step (the same work; disturbed numbers differ anyway, the
## variates being Octave's own, uniform on [-1, 1) as koopinv's).
1;

function y = reference_on_grid (c, ks, order)
  ## y_d^(order)(k step) = a w^order sin (w t + p + order pi/2)
  r = c.reference;
  t = double (ks) * c.step;
  y = r.amplitude * r.frequency ^ order * sin (r.frequency * t + r.phase + order * pi / 2);
endfunction

function Phi = basis_on_grid (c, last)
  ## Eq. (9): row i < 2N is y_d (t_k - d_i dt), d_i = i - N + 1 (advances first), then the
  ## derivatives 1..r; columns k = 0..last.
  k = 0:last;
  Phi = zeros (2 * c.N + c.r, last + 1);
  for i = 0:2 * c.N - 1
    Phi(i + 1, :) = reference_on_grid (c, k - (i - c.N + 1) * c.dt_steps, 0);
  endfor
  for order = 1:c.r
    Phi(2 * c.N + order, :) = reference_on_grid (c, k, order);
  endfor
endfunction

function xi = held_draws (count, hold, columns)
  ## count x columns uniform variates on [-1, 1), each held over `hold` grid points
  xi = 2 * rand (ceil (count / hold), columns) - 1;
  xi = xi(floor ((0:count - 1) / hold) + 1, :);
endfunction

function [measured, clean] = experiments (A, B, C, G, U, t, noise, record)
  ## The experiments driven by the columns of U (grid points x experiments), one block system,
  ## one lsim call; outputs at the grid indices `record` (rows).
  p = columns (U);
  if (noise.w != 0)
    W = noise.w * abs (U) .* held_draws (rows (U), noise.hold_steps, p);
    sys = ss (kron (eye (p), A), kron (eye (p), [B, G]), kron (eye (p), C), zeros (p, 2 * p));
    inputs = zeros (rows (U), 2 * p);
    inputs(:, 1:2:end) = U;
    inputs(:, 2:2:end) = W;
    y = lsim (sys, inputs, t);
  else
    sys = ss (kron (eye (p), A), kron (eye (p), B), kron (eye (p), C), zeros (p, p));
    y = lsim (sys, U, t);
  endif
  clean = y(record + 1, :);
  measured = clean;
  if (noise.h != 0)
    draws = floor (record / noise.hold_steps);
    [~, ~, where] = unique (draws);
    xi = 2 * rand (max (where), p) - 1;
    measured = clean + noise.h * abs (clean) .* xi(where, :);
  endif
endfunction

function result = run_case (c)
  A = c.plant.A; B = c.plant.B(:); C = c.plant.C(:).'; G = c.plant.G(:);
  if (any (c.plant.x0))
    error ("octave_lsim: the peer starts every experiment from x0 = 0");
  endif
  record = c.sample_steps(:);
  last = record(end); H = c.horizon_steps;
  Phi = basis_on_grid (c, max (last, H));
  p = rows (Phi);
  t = (0:last).' * c.step;
  noisy = c.id_noise.w != 0 || c.id_noise.h != 0;
  reps = 1;
  if (noisy)
    reps = c.M;  # noise-free repetitions are all the same experiment
  endif
  O = zeros (p, numel (record));
  for m = 1:reps
    O += experiments (A, B, C, G, Phi(:, 1:last + 1).', t, c.id_noise, record).';  # Eq. (25)
  endfor
  O /= reps;  # Eq. (32)
  Od = reference_on_grid (c, record, 0);  # Eq. (27)
  [U, S, V] = svd (O, "econ");
  s = diag (S);
  k = sum (s > c.rank_threshold * s(1));
  K = U(:, 1:k) * ((V(:, 1:k).' * Od) ./ s(1:k));  # Eq. (29): K = U_k S_k^-1 V_k^T O_d^T
  u = (K.' * Phi(:, 1:H + 1)).';  # Eq. (9)
  [y, y_clean] = experiments (A, B, C, G, u, (0:H).' * c.step, c.track_noise, (0:H).');

  result = struct ("label", c.label, "K", K, "rank", k, "singular_values", s);
  yd = reference_on_grid (c, (0:H).', 0);
  bound = c.divergence_bound * max (abs (yd));
  bad = ! isfinite (y) | ! isfinite (u) | abs (u) > bound | abs (y) > bound;
  if (any (bad))
    result.diverged_at = (find (bad, 1) - 1) * c.step;
    result.metrics = [];
  else
    a = c.window_steps(1) + 1; b = c.window_steps(2) + 1;
    e = y(a:b) - yd(a:b); cl = y_clean(a:b) - yd(a:b);
    inside = record(record >= a - 1 & record <= b - 1) + 1;
    result.diverged_at = [];
    result.metrics = struct ("max_abs_error", max (abs (e)), "rms_error", sqrt (mean (e .^ 2)),
                             "clean_max_abs_error", max (abs (cl)), "clean_rms_error", sqrt (mean (cl .^ 2)),
                             "sample_max_abs_error", max (abs (y(inside) - yd(inside))));
  endif
endfunction

args = argv ();
if (numel (args) != 1)
  error ("usage: octave_lsim.m RESOLVED.json");
endif
pkg load control
studies = jsondecode (fileread (args{1}));
if (! iscell (studies))
  studies = num2cell (studies);
endif
rand ("twister", studies{1}.seed);
runs = {};
for i = 1:numel (studies)
  cases = studies{i}.cases;
  if (! iscell (cases))
    cases = num2cell (cases);
  endif
  results = {};
  for j = 1:numel (cases)
    results{end + 1} = run_case (cases{j});
  endfor
  runs{end + 1} = struct ("study", studies{i}.name, "cases", {results});
endfor
disp (jsonencode (struct ("peer", "octave-lsim", "runs", {runs})));
exit (0);
