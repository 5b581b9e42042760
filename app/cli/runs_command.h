// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Browsing the run database:
///
///     koopinv runs list [--study NAME] [--since DATE] [--limit N] [--json]
///     koopinv runs show ID [--json]
///     koopinv runs diff ID1 ID2 [--json]
///     koopinv runs export ID [--case LABEL] [--format csv|json] [-o FILE]
///     koopinv runs delete ID...
///     koopinv db check [--json]
///
/// Every command takes --db PATH (else KOOPINV_DB, else koopinv.sqlite) and never creates or
/// changes a database it was not asked to change.

#include <QStringList>

namespace koopinv::app {

/// `arguments` is the program followed by the words after `runs` (or `db`).
int runsCommand(const QStringList& arguments);
int dbCommand(const QStringList& arguments);

}  // namespace koopinv::app
