// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file report_folder.h
/// Where a report is written, and how, so that no report is lost or mixed with another
/// (docs/reports.md, "Report folders").
///
/// The folder of a report is OUT/<name>-<first run id>. When that folder exists already, the
/// report goes to the first of <name>-<id>~2, <name>-<id>~3, ... that does not, and nothing
/// that was there is touched; with --force it replaces the folder whole. Either way the report is
/// drawn into a hidden folder beside it, OUT/.<folder>.partial-<pid>, and moved into place by a
/// rename once every file is complete: a report that fails (or a process that is stopped) leaves
/// the old folder as it was and no half-written one. With --force the old folder is moved aside
/// first and removed after the new one is in place.

#include <functional>

#include <QString>
#include <QStringList>

namespace koopinv::app {

/// Checks, before anything is computed or stored, that a report folder can be made under `out`
/// (`option` names it for the message, "--out"): `out` is a folder or can be created as one,
/// and a folder can be created inside it (tried, then removed). Creates nothing that stays.
/// Throws InputError naming `option`, the path and the operating system's reason.
void checkReportParent(const QString& option, const QString& out);

/// The folder a report named `stem` gets under `out`: out/stem when it does not exist or
/// `force`, else out/stem~2, out/stem~3, ... the first that does not exist.
QString reportFolder(const QString& out, const QString& stem, bool force);

/// Runs `draw` on the hidden folder of a FolderWriter (common/files.h) for `folder` and commits
/// it: `folder` exists only with `force`, and is then replaced whole. Returns what `draw`
/// returned, its paths rewritten from the hidden folder to `folder`. On any failure the hidden
/// folder is removed and `folder` is left as it was. Throws InputError when the folder cannot be
/// moved into place.
QStringList publishReportFolder(const QString& folder, bool force, const std::function<QStringList(const QString&)>& draw);

}  // namespace koopinv::app
