// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// koopinv on a real plant (README, "Using koopinv on a real plant"): the method needs no model,
/// so the experiments can be run on hardware.
///
///     design STUDY --out PLAN          the experiments to apply: one CSV (t,u) each, a
///                                      manifest.json and a PLAN.txt in plain words
///     simulate-rig STUDY PLAN --out MEASURED
///                                      plays the rig: applies the plan to the study's plant
///                                      (with its disturbances) and writes the measured CSVs
///     identify PLAN [--measured MEASURED]
///                                      O from the measurements (repetitions averaged,
///                                      Theorem 2), K by Eq. (29), stored as a measured run
///     feedforward RUN --reference REF -o u.csv
///                                      u = <K, Phi> for a desired trajectory
///     simulate-rig STUDY --apply u.csv -o y.csv
///                                      plays the rig for a feedforward input
///
/// Simulated, the loop gives the numbers of `koopinv run`: the same inputs, the same random
/// streams (seed, identification, repetition, experiment), the same assembly of O
/// (assembleOutputs), so the same K.

#include <QStringList>

namespace koopinv::app {

int designCommand(const QStringList& arguments);
int simulateRigCommand(const QStringList& arguments);
int identifyCommand(const QStringList& arguments);
int feedforwardCommand(const QStringList& arguments);

}  // namespace koopinv::app
