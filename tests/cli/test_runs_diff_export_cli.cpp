// SPDX-License-Identifier: GPL-3.0-or-later
// The run database end to end, comparing and moving runs: `runs diff` side by side, `runs export`
// to the bit as CSV and JSON, and `runs delete` removing a run and nothing else; SQLite's own C
// API reads the stored numbers to compare (runs_cli.h).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include "tests/cli/runs_cli.h"
#include "tests/support/raw_sqlite_file.h"

#include <QByteArray>
#include <QJsonArray>
#include <QJsonObject>
#include <QList>
#include <QRegularExpression>

namespace koopinv::testing::runs_cli {
namespace {

TEST_F(RunsCli, DiffShowsTheSeedAndTheMetricsSideBySide) {
  const std::vector<std::int64_t> ids = store(QStringLiteral("paper-disturbed --seeds 7-8"));
  ASSERT_EQ(ids.size(), 2u);
  const Outcome diff = koopinvDb({QStringLiteral("runs"), QStringLiteral("diff"), QString::number(ids[0]), QString::number(ids[1]), QStringLiteral("--json")});
  EXPECT_EQ(diff.exitCode, 1) << diff.err.toStdString();  // differences found
  const QJsonObject result = parseObject(diff.out);
  EXPECT_EQ(result[QStringLiteral("parameters")].toArray(),
            (QJsonArray{QJsonObject{{QStringLiteral("path"), QStringLiteral("seed")}, {QStringLiteral("a"), 7}, {QStringLiteral("b"), 8}}}));
  EXPECT_EQ(result[QStringLiteral("environment")].toArray(), QJsonArray{});
  const QJsonObject metricsA = showJson(ids[0])[QStringLiteral("cases")][0][QStringLiteral("metrics")].toObject();
  const QJsonObject metricsB = showJson(ids[1])[QStringLiteral("cases")][0][QStringLiteral("metrics")].toObject();
  const QJsonArray rows = result[QStringLiteral("metrics")].toArray();
  ASSERT_EQ(rows.size(), 7);  // every metric of docs/output.md, the input's included
  int differing = 0;
  for (const QJsonValue& row : rows) {
    const QString name = row[QStringLiteral("name")].toString();
    EXPECT_EQ(row[QStringLiteral("case")].toString(), QStringLiteral("default"));
    EXPECT_EQ(row[QStringLiteral("a")], metricsA[name]) << name.toStdString();
    EXPECT_EQ(row[QStringLiteral("b")], metricsB[name]) << name.toStdString();
    EXPECT_EQ(row[QStringLiteral("change")].toDouble(), metricsB[name].toDouble() - metricsA[name].toDouble()) << name.toStdString();
    differing += row[QStringLiteral("change")].toDouble() != 0.0;
  }
  EXPECT_GT(differing, 0);  // the disturbance differs with the seed

  const Outcome text = koopinvDb({QStringLiteral("runs"), QStringLiteral("diff"), QString::number(ids[0]), QString::number(ids[1])});
  EXPECT_EQ(text.exitCode, 1);
  const QString out = QString::fromUtf8(text.out);
  EXPECT_TRUE(out.contains(QStringLiteral("parameters that differ:\n  seed: 7 -> 8\ncode and environment that differ: none\n"))) << out.toStdString();
  EXPECT_TRUE(QRegularExpression(QStringLiteral("\n  default +max_abs_error +[0-9.e-]+ +[0-9.e-]+  [+-][0-9.e-]+ \\(x[0-9.]+\\)\n")).match(out).hasMatch())
      << out.toStdString();

  const Outcome self = koopinvDb({QStringLiteral("runs"), QStringLiteral("diff"), QString::number(ids[0]), QString::number(ids[0]), QStringLiteral("--json")});
  EXPECT_EQ(self.exitCode, 0);
  const QJsonObject same = parseObject(self.out);
  EXPECT_EQ(same[QStringLiteral("parameters")].toArray(), QJsonArray{});
  EXPECT_EQ(same[QStringLiteral("environment")].toArray(), QJsonArray{});
  for (const QJsonValue& row : same[QStringLiteral("metrics")].toArray()) {
    if (!row[QStringLiteral("a")].isNull()) {
      EXPECT_EQ(row[QStringLiteral("change")].toDouble(-1), 0.0);
    }
  }
  const Outcome selfText = koopinvDb({QStringLiteral("runs"), QStringLiteral("diff"), QString::number(ids[0]), QString::number(ids[0])});
  EXPECT_EQ(selfText.exitCode, 0);
  EXPECT_TRUE(selfText.out.contains("parameters that differ: none\n")) << selfText.out.toStdString();
}

/// A CSV export: one row of numbers per line after the header; the label column, if any, first.
struct Csv {
  QByteArray header;
  std::vector<QByteArray> labels;
  std::vector<std::vector<double>> columns;  // t, y_d, u, y, y_clean
};

Csv parseCsv(const QByteArray& text, bool withLabel) {
  Csv csv;
  csv.columns.resize(5);
  QList<QByteArray> lines = text.split('\n');
  EXPECT_TRUE(lines.last().isEmpty());  // ends with a newline
  lines.removeLast();
  csv.header = lines.takeFirst();
  for (const QByteArray& line : lines) {
    const QList<QByteArray> fields = line.split(',');
    EXPECT_EQ(fields.size(), withLabel ? 6 : 5) << line.toStdString();
    if (withLabel) csv.labels.push_back(fields.first());
    for (int i = 0; i < 5; ++i) {
      const QByteArray field = fields.value(i + (withLabel ? 1 : 0));
      char* end = nullptr;
      csv.columns[i].push_back(std::strtod(field.constData(), &end));
      EXPECT_EQ(*end, '\0') << field.toStdString();
    }
  }
  return csv;
}

TEST_F(RunsCli, ExportWritesTheStoredSeriesToTheBit) {
  const std::int64_t id = store(QStringLiteral("paper-monte-carlo")).at(0);
  const QString idText = QString::number(id);
  const QStringList labels{QStringLiteral("M=1"), QStringLiteral("M=5"), QStringLiteral("M=10")};
  RawFile raw(db());

  const Outcome all = koopinvDb({QStringLiteral("runs"), QStringLiteral("export"), idText});
  ASSERT_EQ(all.exitCode, 0) << all.err.toStdString();
  const Csv csv = parseCsv(all.out, true);
  EXPECT_EQ(csv.header, "case,t,y_d,u,y,y_clean");
  const std::size_t samples = raw.series(id, labels[0], "t").size();
  ASSERT_EQ(samples, 10001u);  // horizon 100 at step 0.01
  ASSERT_EQ(csv.labels.size(), 3 * samples);

  const Outcome json = koopinvDb({QStringLiteral("runs"), QStringLiteral("export"), idText, QStringLiteral("--format"), QStringLiteral("json")});
  ASSERT_EQ(json.exitCode, 0) << json.err.toStdString();
  const QJsonObject exported = parseObject(json.out);
  EXPECT_EQ(exported[QStringLiteral("run_id")].toInteger(), id);
  EXPECT_EQ(exported[QStringLiteral("study")].toString(), QStringLiteral("paper-monte-carlo"));
  const QJsonArray jsonCases = exported[QStringLiteral("cases")].toArray();
  ASSERT_EQ(jsonCases.size(), 3);

  for (int c = 0; c < 3; ++c) {
    SCOPED_TRACE(labels[c].toStdString());
    EXPECT_EQ(jsonCases[c][QStringLiteral("label")].toString(), labels[c]);
    const auto offset = static_cast<std::ptrdiff_t>(c * samples);
    EXPECT_TRUE(std::all_of(csv.labels.begin() + offset, csv.labels.begin() + offset + static_cast<std::ptrdiff_t>(samples),
                            [&](const QByteArray& label) { return label == labels[c].toUtf8(); }));
    for (int s = 0; s < 5; ++s) {
      const std::vector<double> stored = raw.series(id, labels[c], kSeries[s]);
      const std::vector<double> fromCsv(csv.columns[s].begin() + offset, csv.columns[s].begin() + offset + static_cast<std::ptrdiff_t>(samples));
      std::vector<double> fromJson;
      for (const QJsonValue& v : jsonCases[c][QLatin1String(kSeries[s])].toArray()) fromJson.push_back(v.toDouble(std::nan("")));
      EXPECT_TRUE(sameBits(fromCsv, stored)) << kSeries[s];
      EXPECT_TRUE(sameBits(fromJson, stored)) << kSeries[s];
    }
  }

  // One case: no label column; the same numbers.
  const Outcome one = koopinvDb({QStringLiteral("runs"), QStringLiteral("export"), idText, QStringLiteral("--case"), QStringLiteral("M=5")});
  ASSERT_EQ(one.exitCode, 0) << one.err.toStdString();
  const Csv single = parseCsv(one.out, false);
  EXPECT_EQ(single.header, "t,y_d,u,y,y_clean");
  for (int s = 0; s < 5; ++s) EXPECT_TRUE(sameBits(single.columns[s], raw.series(id, labels[1], kSeries[s]))) << kSeries[s];

  // -o FILE writes what stdout would get, and says so on stderr.
  for (const QString& format : {QStringLiteral("csv"), QStringLiteral("json")}) {
    const QString file = path(QStringLiteral("export.") + format);
    const Outcome written = koopinvDb({QStringLiteral("runs"), QStringLiteral("export"), idText, QStringLiteral("--format"), format, QStringLiteral("-o"), file});
    ASSERT_EQ(written.exitCode, 0) << written.err.toStdString();
    EXPECT_TRUE(written.out.isEmpty());
    EXPECT_EQ(written.err, (QStringLiteral("koopinv: wrote ") + file + QLatin1Char('\n')).toUtf8());
    EXPECT_EQ(fileBytes(file), format == QStringLiteral("csv") ? all.out : json.out);
  }
}

TEST_F(RunsCli, DeleteRemovesTheRunAndNothingElse) {
  const std::vector<std::int64_t> ids = store(QStringLiteral("paper-nominal --seeds 1-3"));
  ASSERT_EQ(ids.size(), 3u);
  const Outcome removed = koopinvDb({QStringLiteral("runs"), QStringLiteral("delete"), QString::number(ids[0]), QString::number(ids[2])});
  ASSERT_EQ(removed.exitCode, 0) << removed.err.toStdString();
  EXPECT_EQ(removed.out, QStringLiteral("deleted run %1\ndeleted run %2\n").arg(ids[0]).arg(ids[2]).toUtf8());
  const Outcome show = koopinvDb({QStringLiteral("runs"), QStringLiteral("show"), QString::number(ids[0])});
  EXPECT_EQ(show.exitCode, 2);
  EXPECT_TRUE(show.err.contains(QStringLiteral("run %1: no such run in %2").arg(ids[0]).arg(db()).toUtf8())) << show.err.toStdString();
  EXPECT_EQ(runIds(listJson()), std::vector<std::int64_t>{ids[1]});
  RawFile raw(db());
  EXPECT_EQ(raw.integer("SELECT count(*) FROM cases"), 1);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM metrics"), 7);  // one entry's 7 metrics
  EXPECT_EQ(raw.integer("SELECT count(*) FROM series"), 5);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM cases WHERE run_id = ?1", ids[1]), 1);
  checkJson();
}

}  // namespace
}  // namespace koopinv::testing::runs_cli
