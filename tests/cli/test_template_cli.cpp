// SPDX-License-Identifier: GPL-3.0-or-later
// The built-in template template-transfer-function: listed, copied as its description says,
// and run, it gives paper-nominal's K.

#include <gtest/gtest.h>

#include <QFile>
#include <QJsonArray>
#include <QTemporaryDir>

#include "tests/support/koopinv_process.h"

namespace koopinv::testing {
namespace {

const QString kTemplate = QStringLiteral("template-transfer-function");

/// The one case of the one run of `koopinv run ... --json`.
QJsonObject onlyCase(const Outcome& run) {
  EXPECT_EQ(run.exitCode, 0) << run.err.toStdString();
  const QJsonArray runs = jsonObject(run.out)[QStringLiteral("runs")].toArray();
  EXPECT_EQ(runs.size(), 1);
  const QJsonArray cases = runs.at(0)[QStringLiteral("cases")].toArray();
  EXPECT_EQ(cases.size(), 1);
  return cases.at(0).toObject();
}

TEST(TemplateStudy, IsListedWithHowToCopyIt) {
  const QTemporaryDir dir;
  const Outcome listed = koopinvIn(dir.path(), {QStringLiteral("studies"), QStringLiteral("--json")});
  ASSERT_EQ(listed.exitCode, 0) << listed.err.toStdString();
  QJsonObject entry;
  for (const QJsonValue& study : jsonObject(listed.out)[QStringLiteral("studies")].toArray())
    if (study[QStringLiteral("name")] == kTemplate) entry = study.toObject();
  ASSERT_FALSE(entry.isEmpty()) << listed.out.toStdString();
  EXPECT_TRUE(entry[QStringLiteral("description")].toString().contains(
      QStringLiteral("koopinv studies show template-transfer-function > mine.json")));
  EXPECT_EQ(entry[QStringLiteral("cases")].toInt(), 1);
}

// Copied with studies show and run from the file, the template gives paper-nominal's K bit for
// bit: the controllable canonical form of (s^2 + s - 2) / (s^4 + 3.5 s^3 + 5.5 s^2 + 4 s + 1)
// is the paper's A, B, C exactly (the denominator is monic, so no coefficient is divided and
// rounded), "G": "input" is the paper's G, and the same arithmetic on the same numbers gives
// the same K. (Another realisation of the plant, e.g. the observable form or a scaled state,
// would change the rounding: K then agrees to round-off only.)
TEST(TemplateStudy, CopiedAndRunGivesPaperNominalsKBitForBit) {
  const QTemporaryDir dir;
  const Outcome shown = koopinvIn(dir.path(), {QStringLiteral("studies"), QStringLiteral("show"), kTemplate});
  ASSERT_EQ(shown.exitCode, 0) << shown.err.toStdString();
  const QString mine = dir.filePath(QStringLiteral("mine.json"));
  QFile file(mine);
  ASSERT_TRUE(file.open(QIODevice::WriteOnly));
  file.write(shown.out);
  file.close();

  const QStringList quiet = {QStringLiteral("--no-store"), QStringLiteral("--json")};
  const QJsonObject copied = onlyCase(koopinvIn(dir.path(), QStringList{QStringLiteral("run"), mine} + quiet));
  const QJsonObject builtin = onlyCase(koopinvIn(dir.path(), QStringList{QStringLiteral("run"), kTemplate} + quiet));
  const QJsonObject nominal = onlyCase(koopinvIn(dir.path(), QStringList{QStringLiteral("run"), QStringLiteral("paper-nominal")} + quiet));
  ASSERT_TRUE(nominal[QStringLiteral("K")].isArray());
  ASSERT_EQ(nominal[QStringLiteral("K")].toArray().size(), 42);  // 2N + r = 42 coefficients
  EXPECT_EQ(copied[QStringLiteral("K")], nominal[QStringLiteral("K")]);
  EXPECT_EQ(builtin[QStringLiteral("K")], nominal[QStringLiteral("K")]);
  EXPECT_EQ(copied[QStringLiteral("singular_values")], nominal[QStringLiteral("singular_values")]);
  EXPECT_EQ(copied[QStringLiteral("metrics")], nominal[QStringLiteral("metrics")]);
  EXPECT_EQ(copied[QStringLiteral("status")], QStringLiteral("ok"));
}

}  // namespace
}  // namespace koopinv::testing
