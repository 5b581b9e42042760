// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/study/report_section.h"

namespace koopinv::app::studyfile {

QJsonObject readReportSection(const Node& node) {
  object(node, {"captions", "claim", "note"});
  QJsonObject section;
  const Node captionsNode = node.field("captions");
  if (!captionsNode.missing()) {
    const QJsonObject captions = object(captionsNode, {"tracking", "error", "monte-carlo"});
    QJsonObject explicitCaptions;
    for (auto it = captions.begin(); it != captions.end(); ++it)
      explicitCaptions.insert(it.key(), nonEmptyString(captionsNode.field(it.key())));
    section.insert("captions", explicitCaptions);
  }
  const Node claimNode = node.field("claim");
  if (!claimNode.missing()) {
    object(claimNode, {"kind", "bound", "text", "heading"});
    const QStringList kinds = {"max-error", "relative-bound", "falls-with-repetitions"};
    const qsizetype kind = choice(claimNode.field("kind"), kinds);
    QJsonObject claim{{"kind", kinds[kind]}, {"text", nonEmptyString(claimNode.field("text"))}};
    const Node boundNode = claimNode.field("bound");
    if (kind == 2) {
      if (!boundNode.missing())
        throw InputError(boundNode.path, QStringLiteral("applies to the kinds max-error and relative-bound, not falls-with-repetitions"));
    } else {
      claim.insert("bound", number(boundNode, Range::positive));
    }
    const Node headingNode = claimNode.field("heading");
    claim.insert("heading", headingNode.missing() ? QStringLiteral("claim") : nonEmptyString(headingNode));
    section.insert("claim", claim);
  }
  const Node noteNode = node.field("note");
  if (!noteNode.missing()) section.insert("note", nonEmptyString(noteNode));
  return section;
}

}  // namespace koopinv::app::studyfile

namespace koopinv::app {

QJsonObject withoutPresentation(QJsonObject document) {
  document.remove(QStringLiteral("report"));
  return document;
}

}  // namespace koopinv::app
