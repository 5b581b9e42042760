// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file commands.h
/// The commands of koopinv, one file each (app/cli/<name>_command.cpp); runCli (cli.h)
/// dispatches to them. Each takes the program followed by the words after its name, parses its
/// options (command_line.h), calls the rooms that do the work and writes its output; each has
/// --help. Exit codes: exit_codes.h.
///
///     run [STUDY...]                  identify K and track the references, store, report
///     report ID...                    a report of stored runs
///     studies [show NAME]             the built-in studies
///     runs list|show|diff|export|delete
///                                     browse the run database
///     db check | merge                 the run database's integrity; merge a sharded study's files
///     compare REF NEW                 figures against their references (compare_command.h)
///     design STUDY --out PLAN         the experiments of a real plant, as files
///     simulate-rig STUDY PLAN --out DIR | STUDY --apply u.csv -o y.csv
///                                     play the rig in simulation
///     identify PLAN [--measured DIR]  K from measured outputs, stored as a run
///     feedforward RUN --reference REF -o u.csv
///                                     u = <K, Phi> for a desired trajectory

#include <QStringList>

namespace koopinv::app {

int runCommand(const QStringList& arguments);
int reportCommand(const QStringList& arguments);
int studiesCommand(const QStringList& arguments);
int runsCommand(const QStringList& arguments);
int dbCommand(const QStringList& arguments);
int designCommand(const QStringList& arguments);
int simulateRigCommand(const QStringList& arguments);
int identifyCommand(const QStringList& arguments);
int feedforwardCommand(const QStringList& arguments);
int plotCommand(const QStringList& arguments);

}  // namespace koopinv::app
