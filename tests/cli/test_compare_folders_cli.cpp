// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv compare end to end on folders: missing and extra files, --update replacing exactly
// the references that differ, and the summary page (index.html). The reports are those of
// compare_cli.h, made lazily; ctest runs each test in a process of its own.

#include <map>

#include <gtest/gtest.h>

#include <QDateTime>
#include <QDir>
#include <QDirIterator>
#include <QFileInfo>

#include "tests/cli/compare_cli.h"

namespace koopinv::testing::compare_cli {
namespace {

// --- directories ------------------------------------------------------------------------------

TEST(Compare, MissingAndExtraFilesInDirectoriesAreDifferences) {
  Reports& r = reports();
  const QString ref = r.reference();
  const QString next = r.path(QStringLiteral("next"));
  copyTree(ref, next);
  QFile::remove(QDir(next).filePath(QStringLiteral("fig3-identification.png")));
  QFile::remove(QDir(next).filePath(QStringLiteral("fig3-identification.pdf")));
  QFile::remove(QDir(next).filePath(QStringLiteral("fig3-identification.json")));
  writeFile(QDir(next).filePath(QStringLiteral("extra/fig9-new.png")), readFile(in(ref, "fig1-tracking.png")));
  writeFile(QDir(next).filePath(QStringLiteral("notes.txt")), "a file that is not a figure\n");
  writeFile(QDir(next).filePath(QStringLiteral("stray.json")), "{}");  // no figure of that stem: ignored

  const Outcome text = compare({ref, next, QStringLiteral("--out"), r.path(QStringLiteral("c-missing"))});
  EXPECT_EQ(text.exitCode, 1);
  EXPECT_TRUE(text.out.contains("missing in NEW    fig3-identification.png")) << text.out.toStdString();
  EXPECT_TRUE(text.out.contains("extra in NEW      extra/fig9-new.png")) << text.out.toStdString();
  EXPECT_TRUE(text.out.contains("ignored: notes.txt (NEW only), stray.json (NEW only)")) << text.out.toStdString();

  const QJsonObject result = compareJson({ref, next, QStringLiteral("--out"), r.path(QStringLiteral("c-missing"))}, 1);
  EXPECT_EQ(result[QStringLiteral("missing")].toArray(),
            (QJsonArray{QStringLiteral("fig3-identification.json"), QStringLiteral("fig3-identification.pdf"), QStringLiteral("fig3-identification.png")}));
  EXPECT_EQ(result[QStringLiteral("extra")].toArray(), QJsonArray{QStringLiteral("extra/fig9-new.png")});
  EXPECT_EQ(figure(result, QStringLiteral("fig3-identification.pdf"))[QStringLiteral("status")].toString(), QStringLiteral("missing in NEW"));
  EXPECT_EQ(figure(result, QStringLiteral("extra/fig9-new.png"))[QStringLiteral("status")].toString(), QStringLiteral("extra in NEW"));
  EXPECT_EQ(figure(result, QStringLiteral("fig1-tracking.png"))[QStringLiteral("status")].toString(), QStringLiteral("identical"));
  // Differences first.
  const QJsonArray figures = result[QStringLiteral("figures")].toArray();
  EXPECT_NE(figures.first()[QStringLiteral("status")].toString(), QStringLiteral("identical"));
  EXPECT_EQ(figures.last()[QStringLiteral("status")].toString(), QStringLiteral("identical"));

  // A sidecar missing beside a figure present on both sides is a difference of that figure.
  QFile::remove(QDir(next).filePath(QStringLiteral("fig2-error.json")));
  const QJsonObject noSidecar = compareJson({ref, next, QStringLiteral("--out"), r.path(QStringLiteral("c-missing"))}, 1);
  const QJsonObject error = figure(noSidecar, QStringLiteral("fig2-error.png"));
  EXPECT_EQ(error[QStringLiteral("status")].toString(), QStringLiteral("differs"));
  EXPECT_TRUE(error[QStringLiteral("problems")][0].toString().startsWith(QStringLiteral("no sidecar beside the new figure")));
}

/// Every file under `root` with its modification time.
std::map<QString, QDateTime> modified(const QString& root) {
  std::map<QString, QDateTime> times;
  QDirIterator it(root, QDir::Files, QDirIterator::Subdirectories);
  while (it.hasNext()) {
    const QString path = it.next();
    times[QDir(root).relativeFilePath(path)] = QFileInfo(path).lastModified();
  }
  return times;
}

TEST(Compare, UpdateReplacesExactlyTheDifferingReferences) {
  Reports& r = reports();
  const QString refs = r.path(QStringLiteral("refs"));
  copyTree(r.reference(), refs);
  writeFile(QDir(refs).filePath(QStringLiteral("old-only.png")), readFile(in(r.reference(), "fig1-tracking.png")));
  const QString next = r.path(QStringLiteral("next-update"));
  copyTree(r.changed(), next);
  writeFile(QDir(next).filePath(QStringLiteral("sub/added.png")), readFile(in(r.reference(), "fig3-identification.png")));
  // Age every reference, so that a file written by --update is told by its time.
  const QDateTime old(QDate(2020, 1, 1), QTime(0, 0), Qt::UTC);
  for (const auto& [path, time] : modified(refs)) {
    QFile file(QDir(refs).filePath(path));
    ASSERT_TRUE(file.open(QIODevice::ReadWrite));
    ASSERT_TRUE(file.setFileTime(old, QFileDevice::FileModificationTime));
  }

  const Outcome update = compare({QStringLiteral("--update"), refs, next});
  EXPECT_EQ(update.exitCode, 0) << update.out.toStdString() << update.err.toStdString();
  EXPECT_TRUE(update.out.contains(QStringLiteral("replacing %1 by %2").arg(QDir(refs).filePath(QStringLiteral("fig1-tracking.png")),
                                                                            QDir(next).filePath(QStringLiteral("fig1-tracking.png"))).toUtf8()))
      << update.out.toStdString();
  EXPECT_TRUE(update.out.contains(QStringLiteral("and its sidecar %1").arg(QDir(refs).filePath(QStringLiteral("fig1-tracking.json"))).toUtf8()));
  EXPECT_TRUE(update.out.contains(QStringLiteral("adding %1").arg(QDir(refs).filePath(QStringLiteral("sub/added.png"))).toUtf8()));
  EXPECT_TRUE(update.out.contains(QStringLiteral("keeping %1: missing in NEW (not deleted)").arg(QDir(refs).filePath(QStringLiteral("old-only.png"))).toUtf8()));

  // Rewritten: the figures whose data or pixels changed, their sidecars, and the added figure;
  // report.pdf (its figure pages differ). Untouched: the identification figure and its sidecar.
  std::set<QString> rewritten;
  for (const auto& [path, time] : modified(refs))
    if (time != old) rewritten.insert(path);
  const std::set<QString> expected{QStringLiteral("fig1-tracking.png"), QStringLiteral("fig1-tracking.pdf"), QStringLiteral("fig1-tracking.json"),
                                   QStringLiteral("fig2-error.png"), QStringLiteral("fig2-error.pdf"), QStringLiteral("fig2-error.json"),
                                   QStringLiteral("report.pdf"), QStringLiteral("sub/added.png")};
  EXPECT_EQ(rewritten, expected);
  for (const QString& path : expected)
    EXPECT_EQ(readFile(QDir(refs).filePath(path)), readFile(QDir(next).filePath(path))) << path.toStdString();
  EXPECT_TRUE(QFileInfo::exists(QDir(refs).filePath(QStringLiteral("old-only.png"))));
  EXPECT_FALSE(QFileInfo::exists(QDir(refs).filePath(QStringLiteral("koopinv-compare")))) << "--update writes no summary";

  // Now only the kept reference differs.
  const QJsonObject after = compareJson({refs, next, QStringLiteral("--out"), r.path(QStringLiteral("c-after"))}, 1);
  EXPECT_EQ(after[QStringLiteral("missing")].toArray(), QJsonArray{QStringLiteral("old-only.png")});
  EXPECT_TRUE(after[QStringLiteral("extra")].toArray().isEmpty());
  for (const QJsonValue& f : after[QStringLiteral("figures")].toArray())
    if (f[QStringLiteral("path")].toString() != QStringLiteral("old-only.png")) {
      EXPECT_EQ(f[QStringLiteral("status")].toString(), QStringLiteral("identical")) << f[QStringLiteral("path")].toString().toStdString();
    }

  // A single file, and a reference that does not exist yet.
  const QString fresh = r.path(QStringLiteral("fresh/fig1-tracking.png"));
  const Outcome add = compare({QStringLiteral("--update"), fresh, QDir(next).filePath(QStringLiteral("fig1-tracking.png"))});
  EXPECT_EQ(add.exitCode, 0) << add.err.toStdString();
  EXPECT_EQ(readFile(fresh), readFile(QDir(next).filePath(QStringLiteral("fig1-tracking.png"))));
  EXPECT_EQ(readFile(r.path(QStringLiteral("fresh/fig1-tracking.json"))), readFile(QDir(next).filePath(QStringLiteral("fig1-tracking.json"))));
}

// --- the summary page -------------------------------------------------------------------------

TEST(Compare, TheSummaryPageIsSelfContainedAndListsEveryPair) {
  Reports& r = reports();
  const QString out = r.path(QStringLiteral("c-summary"));
  const QJsonObject result = compareJson({r.reference(), r.changed(), QStringLiteral("--out"), out}, 1);
  const QString index = QDir(out).filePath(QStringLiteral("index.html"));
  EXPECT_EQ(result[QStringLiteral("summary")].toString(), index);
  const QString html = QString::fromUtf8(readFile(index));
  ASSERT_TRUE(html.startsWith(QStringLiteral("<!DOCTYPE html>")));
  EXPECT_TRUE(html.trimmed().endsWith(QStringLiteral("</html>")));
  // Self-contained: no URL to fetch, no script; every image inline.
  for (const char* outside : {"http:", "https:", "<script", "<link", "@import", "file:", "url("})
    EXPECT_FALSE(html.contains(QString::fromLatin1(outside))) << outside;
  const QRegularExpression sources(QStringLiteral("src=\"([^\"]{0,30})"));
  int images = 0;
  for (QRegularExpressionMatchIterator it = sources.globalMatch(html); it.hasNext(); ++images)
    EXPECT_TRUE(it.next().captured(1).startsWith(QStringLiteral("data:image/png;base64,")));
  // Every pair is listed, the differing first; a differing pair shows reference, new and diff.
  const QJsonArray figures = result[QStringLiteral("figures")].toArray();
  qsizetype last = -1;
  for (const QJsonValue& f : figures) {
    const QString row = QStringLiteral(">%1</a></td>").arg(f[QStringLiteral("path")].toString());
    const qsizetype at = html.indexOf(row);
    EXPECT_GT(at, last) << row.toStdString();
    last = at;
  }
  EXPECT_LT(html.indexOf(QStringLiteral(">fig1-tracking.png</a>")), html.indexOf(QStringLiteral(">fig3-identification.png</a>")));
  EXPECT_GE(images, 4 * 3 + 3);  // 4 differing figures x 3, report.pdf's differing pages, thumbnails
  EXPECT_TRUE(html.contains(QStringLiteral("&quot;default: y_d&quot;: max |a - b| = 0.05")));
  // The embedded diff image is the one written beside the page.
  const QByteArray diff = readFile(QDir(out).filePath(QStringLiteral("fig1-tracking.png-diff.png")));
  EXPECT_TRUE(html.contains(QString::fromLatin1(diff.toBase64())));
}

}  // namespace
}  // namespace koopinv::testing::compare_cli
