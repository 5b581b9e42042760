// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/compare/update_plan.h"

#include <set>

#include <QDir>
#include <QFileInfo>

#include "common/errors.h"
#include "common/files.h"
#include "reports/compare/comparison_text.h"
#include "reports/base/sidecar.h"

namespace koopinv::reports {

UpdatePlan planUpdate(const ComparisonSummary& summary) {
  UpdatePlan plan;
  std::set<QString> scheduled;
  plan.text = headerText(summary) + countsLine(summary);
  for (const SummaryEntry& e : summary.entries) {
    const QString to = summary.directories ? QDir(summary.reference).filePath(e.path) : summary.reference;
    const QString from = summary.directories ? QDir(summary.candidate).filePath(e.path) : summary.candidate;
    if (e.status == SummaryEntry::Status::missingInNew) {
      plan.text += QStringLiteral("keeping %1: missing in NEW (not deleted)\n").arg(to);
      plan.kept.append(to);
      continue;
    }
    if (e.status != SummaryEntry::Status::differs && e.status != SummaryEntry::Status::extraInNew) continue;
    plan.text += e.comparison ? QStringLiteral("replacing %1 by %2 (%3)\n").arg(to, from, e.comparison->problems.join(QStringLiteral("; ")))
                              : QStringLiteral("adding %1 from %2 (missing in REF)\n").arg(to, from);
    plan.copies.push_back({from, to});
    QJsonObject r{{QStringLiteral("reference"), to}, {QStringLiteral("new"), from}};
    const QString fromSidecar = sidecarPath(from), toSidecar = sidecarPath(to);
    // A PNG and a PDF of one stem share their sidecar: it is copied once.
    if (QFileInfo(fromSidecar).isFile() && scheduled.insert(toSidecar).second &&
        (!QFileInfo(toSidecar).isFile() || readNamedFile(fromSidecar) != readNamedFile(toSidecar))) {
      plan.text += QStringLiteral("  and its sidecar %1 by %2\n").arg(toSidecar, fromSidecar);
      plan.copies.push_back({fromSidecar, toSidecar});
      r[QStringLiteral("sidecar")] = toSidecar;
    }
    plan.replaced.append(r);
  }
  if (plan.copies.empty()) {
    plan.text += QStringLiteral("nothing to replace: the references match\n");
  } else {
    plan.done = QStringLiteral("replaced %1 file(s) in %2\n").arg(plan.copies.size()).arg(summary.reference);
  }
  return plan;
}

void applyUpdate(const UpdatePlan& plan) {
  for (const Replacement& copy : plan.copies) {
    const QString folder = QFileInfo(copy.to).absolutePath();
    if (!QDir().mkpath(folder)) throw InputError(QString(), QStringLiteral("%1: cannot create the folder").arg(folder));
    writeFileAtomically(copy.to, readNamedFile(copy.from));
  }
}

QJsonObject updateJson(const ComparisonSummary& summary, const UpdatePlan& plan) {
  QJsonObject document = summaryJson(summary);
  QJsonArray figures;
  for (const SummaryEntry& e : summary.entries) figures.append(entryJson(e, QString()));
  document[QStringLiteral("figures")] = figures;
  document[QStringLiteral("replaced")] = plan.replaced;
  document[QStringLiteral("kept")] = plan.kept;
  return document;
}

}  // namespace koopinv::reports
