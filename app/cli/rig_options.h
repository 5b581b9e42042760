// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file rig_options.h
/// The options the real-plant commands share: --case (which case of a study runs on the plant)
/// and --seed (the random streams simulate-rig draws).

#include <cstddef>
#include <cstdint>

#include <QCommandLineParser>

#include "app/study/study_file.h"

namespace koopinv::app {

/// The one identifiable case of a study: --case LABEL, or the only koopman case. A sweep, a
/// baseline or an ambiguous choice is refused, naming --case.
std::size_t chooseCase(const LoadedStudy& loaded, const QCommandLineParser& parser);

/// --seed N, else the study's seed.
std::uint64_t seedOf(const QCommandLineParser& parser, const LoadedStudy& loaded);

}  // namespace koopinv::app
