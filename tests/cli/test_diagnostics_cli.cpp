// SPDX-License-Identifier: GPL-3.0-or-later
// Results that warn when they cannot be trusted (core/diagnostics.h, docs/diagnostics.md), end to
// end through the binary: the silent cases a user met (samples before the reference moves,
// samples inside the start transient, a disturbance on a plant without G), the operator applied
// outside its training, and a shift dt much finer than the training needs, where the tracking
// error explodes. Each warning is on stderr, in --json, stored in the database and shown by
// runs show; --strict exits 1 with the run stored; the paper's Section V studies and the other
// built-in studies do not warn where they should not.

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>

#include "tests/support/koopinv_process.h"

namespace koopinv::testing {
namespace {

QStringList words(const QString& line) { return line.split(QLatin1Char(' '), Qt::SkipEmptyParts); }

/// The paper-nominal study with `identification` and `plant` replaced where given, as a file in dir.
QString paperVariant(const QTemporaryDir& dir, const QString& name, const QJsonObject& identification,
                     const QJsonObject& plant = {}, const QJsonObject& reference = {}) {
  QJsonObject study{
      {QStringLiteral("name"), name},
      {QStringLiteral("seed"), 1},
      {QStringLiteral("relative_degree"), 2},
      {QStringLiteral("operator"), QJsonObject{{QStringLiteral("N"), 20}, {QStringLiteral("dt"), 0.5}}},
      {QStringLiteral("tracking"), QJsonObject{{QStringLiteral("horizon"), 100}, {QStringLiteral("window"), QJsonArray{50.5, 100}}}},
      {QStringLiteral("cases"), QJsonArray{QJsonObject{{QStringLiteral("label"), QStringLiteral("default")}}}},
  };
  study[QStringLiteral("plant")] =
      plant.isEmpty() ? QJsonObject{{QStringLiteral("A"), QJsonArray{QJsonArray{0, 1, 0, 0}, QJsonArray{0, 0, 1, 0},
                                                                      QJsonArray{0, 0, 0, 1}, QJsonArray{-1, -4, -5.5, -3.5}}},
                                    {QStringLiteral("B"), QJsonArray{0, 0, 0, 1}},
                                    {QStringLiteral("C"), QJsonArray{-2, 1, 1, 0}}}
                      : plant;
  study[QStringLiteral("reference")] =
      reference.isEmpty() ? QJsonObject{{QStringLiteral("kind"), QStringLiteral("sine")}, {QStringLiteral("amplitude"), 1},
                                        {QStringLiteral("frequency"), 0.1}, {QStringLiteral("phase"), 0}}
                          : reference;
  QJsonObject id{{QStringLiteral("samples"),
                  QJsonObject{{QStringLiteral("first"), 50.5}, {QStringLiteral("step"), 0.5}, {QStringLiteral("count"), 100}}}};
  for (auto it = identification.begin(); it != identification.end(); ++it) id[it.key()] = it.value();
  study[QStringLiteral("identification")] = id;
  const QString path = dir.filePath(name + QStringLiteral(".json"));
  QFile file(path);
  EXPECT_TRUE(file.open(QIODevice::WriteOnly));
  file.write(QJsonDocument(study).toJson());
  return path;
}

/// Every entry's warning codes of a --json document, by entry label (the entries of one run).
std::map<QString, QStringList> codesByEntry(const QJsonObject& document) {
  std::map<QString, QStringList> codes;
  EXPECT_EQ(document[QStringLiteral("runs")].toArray().size(), 1);
  for (const QJsonValue run : document[QStringLiteral("runs")].toArray())
    for (const QJsonValue entry : run.toObject()[QStringLiteral("cases")].toArray()) {
      const QJsonObject e = entry.toObject();
      QStringList list;
      for (const QJsonValue w : e[QStringLiteral("warnings")].toArray()) {
        list << w.toObject()[QStringLiteral("code")].toString();
        EXPECT_FALSE(w.toObject()[QStringLiteral("message")].toString().isEmpty());
      }
      codes[e[QStringLiteral("label")].toString()] = list;
    }
  return codes;
}

/// One silent case of a new user's: it now warns with `code` on stderr (saying what to change),
/// in --json and in the database; --strict exits 1 and the run is stored all the same.
void expectWarns(const QTemporaryDir& dir, const QString& study, const QString& code, const QString& advice) {
  const Outcome plain = koopinvIn(dir.path(), {QStringLiteral("run"), study, QStringLiteral("--no-report"), QStringLiteral("--db"),
                                               QStringLiteral("w.sqlite")});
  EXPECT_EQ(plain.exitCode, 0) << plain.err.toStdString();
  const QString err = QString::fromUtf8(plain.err);
  EXPECT_TRUE(err.contains(QStringLiteral("koopinv: warning: ")) && err.contains(QStringLiteral("[%1]").arg(code))) << err.toStdString();
  EXPECT_TRUE(err.contains(advice)) << err.toStdString();

  const Outcome json = koopinvIn(dir.path(), {QStringLiteral("run"), study, QStringLiteral("--no-store"), QStringLiteral("--json")});
  EXPECT_EQ(json.exitCode, 0);
  const auto codes = codesByEntry(jsonObject(json.out));
  ASSERT_EQ(codes.size(), 1u);
  EXPECT_TRUE(codes.begin()->second.contains(code)) << codes.begin()->second.join(QLatin1Char(',')).toStdString();

  const Outcome shown = koopinvIn(dir.path(), words(QStringLiteral("runs show 1 --db w.sqlite")));
  EXPECT_TRUE(QString::fromUtf8(shown.out).contains(QStringLiteral("warning [%1]: ").arg(code))) << shown.out.toStdString();

  const Outcome strict = koopinvIn(dir.path(), {QStringLiteral("run"), study, QStringLiteral("--no-report"), QStringLiteral("--strict"),
                                                QStringLiteral("--db"), QStringLiteral("strict.sqlite")});
  EXPECT_EQ(strict.exitCode, 1);
  EXPECT_TRUE(QString::fromUtf8(strict.err).contains(QStringLiteral("koopinv: --strict: "))) << strict.err.toStdString();
  const Outcome listed = koopinvIn(dir.path(), words(QStringLiteral("runs list --db strict.sqlite --json")));
  EXPECT_EQ(jsonObject(listed.out)[QStringLiteral("runs")].toArray().size(), 1) << "--strict stores the run";
  QFile::remove(dir.filePath(QStringLiteral("w.sqlite")));
  QFile::remove(dir.filePath(QStringLiteral("strict.sqlite")));
}

TEST(Diagnostics, SamplesBeforeTheReferenceMovesWarnThatOIsZero) {
  const QTemporaryDir dir;
  const QJsonObject step{{QStringLiteral("kind"), QStringLiteral("smooth-step")}, {QStringLiteral("from"), 0},
                         {QStringLiteral("to"), 1}, {QStringLiteral("start"), 35}, {QStringLiteral("end"), 45}};
  const QString study = paperVariant(
      dir, QStringLiteral("early-samples"),
      {{QStringLiteral("samples"), QJsonObject{{QStringLiteral("first"), 20}, {QStringLiteral("step"), 0.5}, {QStringLiteral("count"), 10}}}},
      {}, step);
  expectWarns(dir, study, QStringLiteral("outputs-zero"), QStringLiteral("Place the samples after it moves"));
}

TEST(Diagnostics, SamplesInsideTheStartTransientSayHowLongToWait) {
  const QTemporaryDir dir;
  const QString study = paperVariant(
      dir, QStringLiteral("transient"),
      {{QStringLiteral("samples"), QJsonObject{{QStringLiteral("first"), 0}, {QStringLiteral("step"), 0.5}, {QStringLiteral("count"), 100}}}});
  // The slowest pole of the paper's plant is -0.5: e^(-0.5 t) <= 1e-6 from t = ln(1e6) / 0.5 = 27.63 s.
  expectWarns(dir, study, QStringLiteral("samples-in-transient"), QStringLiteral("start the samples at t >= 27.63 s"));
}

TEST(Diagnostics, ADisturbanceOnATransferFunctionWithoutGSaysItDoesNothing) {
  const QTemporaryDir dir;
  const QJsonObject plant{{QStringLiteral("numerator"), QJsonArray{1, 1, -2}},
                          {QStringLiteral("denominator"), QJsonArray{1, 3.5, 5.5, 4, 1}}};
  const QString study = paperVariant(
      dir, QStringLiteral("no-g"),
      {{QStringLiteral("disturbance"), QJsonObject{{QStringLiteral("w"), 0.2}, {QStringLiteral("h"), 0}, {QStringLiteral("hold"), 0.01}}}},
      plant);
  expectWarns(dir, study, QStringLiteral("disturbance-no-effect"), QStringLiteral("identification.disturbance.w = 0.2 does nothing"));
}

TEST(Diagnostics, TheSineTrainedOperatorWarnsOutsideItsTrainingAndTheMultisineTrainedOneDoesNot) {
  const QTemporaryDir dir;
  const Outcome run = koopinvIn(dir.path(), words(QStringLiteral("run generalization --no-store --json")));
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const auto codes = codesByEntry(jsonObject(run.out));
  for (const QString& reference : {QStringLiteral("smooth step"), QStringLiteral("fast step"), QStringLiteral("multisine")}) {
    EXPECT_EQ(codes.at(QStringLiteral("sine-trained (paper) / ") + reference), QStringList{QStringLiteral("outside-training")});
    EXPECT_EQ(codes.at(QStringLiteral("multisine per-basis / ") + reference), QStringList{});
    EXPECT_EQ(codes.at(QStringLiteral("multisine shifted / ") + reference), QStringList{});
  }
}

TEST(Diagnostics, ThePapersSectionFiveStudiesHaveNoWarning) {
  const QTemporaryDir dir;
  const Outcome run = koopinvIn(dir.path(), words(QStringLiteral("run paper --no-store --json --strict")));
  EXPECT_EQ(run.exitCode, 0) << run.err.toStdString();
  EXPECT_FALSE(run.err.contains("warning")) << run.err.toStdString();
  int entries = 0;
  for (const QJsonValue r : jsonObject(run.out)[QStringLiteral("runs")].toArray())
    for (const QJsonValue entry : r.toObject()[QStringLiteral("cases")].toArray()) {
      ++entries;
      EXPECT_EQ(entry.toObject()[QStringLiteral("warnings")].toArray().size(), 0)
          << entry.toObject()[QStringLiteral("label")].toString().toStdString();
    }
  EXPECT_EQ(entries, 5);  // paper-nominal, paper-disturbed, paper-monte-carlo M = 1, 5, 10
}

// examples/diagnostics/fine-dt.json: with dt = 0.25 and 0.1 the steps' errors explode (up to
// 1.5 and 13, against 1.4e-4 at dt = 0.5). Every entry whose error exceeds 0.1 (a tenth of the
// references' size) warns ill-determined; every entry whose error exceeds 0.01 (70 times the
// dt = 0.5 operator's) warns something (ill-determined, or large-residual for the multisine at
// dt = 0.1); the dt = 0.5 case warns nothing.
TEST(Diagnostics, AShiftMuchFinerThanTheTrainingNeedsWarnsWhereTheErrorExplodes) {
  const QTemporaryDir dir;
  const Outcome run = koopinvIn(
      dir.path(), {QStringLiteral("run"), QStringLiteral(KOOPINV_SOURCE_DIR "/examples/diagnostics/fine-dt.json"),
                   QStringLiteral("--no-store"), QStringLiteral("--json")});
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const QJsonObject document = jsonObject(run.out);
  const auto codes = codesByEntry(document);
  ASSERT_EQ(codes.size(), 9u);
  std::map<QString, double> error;
  for (const QJsonValue entry : document[QStringLiteral("runs")].toArray()[0].toObject()[QStringLiteral("cases")].toArray())
    error[entry.toObject()[QStringLiteral("label")].toString()] =
        entry.toObject()[QStringLiteral("metrics")].toObject()[QStringLiteral("max_abs_error")].toDouble();
  int exploded = 0;
  for (const auto& [label, list] : codes) {
    SCOPED_TRACE(label.toStdString());
    if (label.startsWith(QStringLiteral("dt 0.5 /"))) {
      EXPECT_LT(error.at(label), 2e-4);
      EXPECT_TRUE(list.isEmpty());
      continue;
    }
    if (error.at(label) > 0.1) {
      ++exploded;
      EXPECT_TRUE(list.contains(QStringLiteral("ill-determined")));
    }
    if (error.at(label) > 0.01) {
      EXPECT_FALSE(list.isEmpty());
    }
  }
  EXPECT_EQ(exploded, 3);  // the fast step at dt = 0.25, both steps at dt = 0.1
  EXPECT_GT(error.at(QStringLiteral("dt 0.1 / fast step")), 1.0);
}

// koopinv feedforward applies a stored K to a new trajectory: the paper's sine-trained K on a
// smooth step warns outside-training (18% of the step's basis outside the training span), on
// the sine it was trained on it does not; the input is written either way.
TEST(Diagnostics, FeedforwardWarnsWhenTheTrajectoryIsOutsideTheTraining) {
  const QTemporaryDir dir;
  ASSERT_EQ(koopinvIn(dir.path(), words(QStringLiteral("run paper-nominal --no-report --db r.sqlite"))).exitCode, 0);
  const auto write = [&](const QString& name, const QByteArray& text) {
    QFile file(dir.filePath(name));
    ASSERT_TRUE(file.open(QIODevice::WriteOnly));
    file.write(text);
  };
  write(QStringLiteral("step.json"), R"({"kind": "smooth-step", "from": 0, "to": 1, "start": 40, "end": 50})");
  write(QStringLiteral("sine.json"), R"({"kind": "sine", "amplitude": 2, "frequency": 0.1, "phase": 0.3})");
  const Outcome step = koopinvIn(dir.path(), words(QStringLiteral("feedforward 1 --db r.sqlite --reference step.json -o u.csv")));
  EXPECT_EQ(step.exitCode, 0) << step.err.toStdString();
  EXPECT_TRUE(step.err.contains("koopinv: warning: feedforward: the reference lies outside what the operator was trained on: 17.89% "))
      << step.err.toStdString();
  EXPECT_TRUE(QFile::exists(dir.filePath(QStringLiteral("u.csv"))));
  const Outcome sine = koopinvIn(dir.path(), words(QStringLiteral("feedforward 1 --db r.sqlite --reference sine.json -o v.csv")));
  EXPECT_EQ(sine.exitCode, 0) << sine.err.toStdString();
  EXPECT_FALSE(sine.err.contains("warning")) << sine.err.toStdString();
}

// The ill-determined warning is justified on the built-in studies: none of them warns it,
// 5% disturbances included (the generalization study's noisy cases predict 0.45-0.59 of RMS(u)).
TEST(Diagnostics, NoBuiltInStudyWarnsIllDetermined) {
  const QTemporaryDir dir;
  for (const QString& study : {QStringLiteral("paper"), QStringLiteral("generalization"), QStringLiteral("generalization-n40"),
                              QStringLiteral("noise-sweep"), QStringLiteral("paper-sweep")}) {
    const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), study, QStringLiteral("--no-store"), QStringLiteral("--json")});
    ASSERT_EQ(run.exitCode, 0) << study.toStdString() << ": " << run.err.toStdString();
    int entries = 0;
    for (const QJsonValue r : jsonObject(run.out)[QStringLiteral("runs")].toArray())  // noise-sweep: a run per seed
      for (const QJsonValue entry : r.toObject()[QStringLiteral("cases")].toArray()) {
        ++entries;
        for (const QJsonValue w : entry.toObject()[QStringLiteral("warnings")].toArray())
          EXPECT_NE(w.toObject()[QStringLiteral("code")].toString(), QStringLiteral("ill-determined"))
              << study.toStdString() << ": " << entry.toObject()[QStringLiteral("label")].toString().toStdString();
      }
    EXPECT_GT(entries, 0) << study.toStdString();
  }
}

}  // namespace
}  // namespace koopinv::testing
