// SPDX-License-Identifier: GPL-3.0-or-later
// End-to-end tests: the real koopinv binary, run as a user runs it.
#include <gtest/gtest.h>

#include <functional>

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>

namespace {

struct Outcome {
  int exitCode = -1;
  QByteArray out, err;
};

/// Every run of this test process stores into its own database and renders its reports into
/// its own folder, never into the source or build tree.
const QTemporaryDir& testDirectory() {
  static const QTemporaryDir dir;
  return dir;
}

Outcome koopinv(const QStringList& arguments) {
  QProcess process;
  QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
  environment.insert(QStringLiteral("KOOPINV_DB"), testDirectory().filePath(QStringLiteral("koopinv.sqlite")));
  process.setProcessEnvironment(environment);
  process.setWorkingDirectory(testDirectory().path());
  process.start(QStringLiteral(KOOPINV_BINARY), arguments);
  EXPECT_TRUE(process.waitForFinished(120000)) << arguments.join(' ').toStdString();
  return {process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1,
          process.readAllStandardOutput(), process.readAllStandardError()};
}

QJsonObject parseObject(const QByteArray& bytes) {
  QJsonParseError error;
  const QJsonDocument document = QJsonDocument::fromJson(bytes, &error);
  EXPECT_EQ(error.error, QJsonParseError::NoError) << error.errorString().toStdString();
  return document.object();
}

QByteArray readFile(const QString& path) {
  QFile file(path);
  EXPECT_TRUE(file.open(QIODevice::ReadOnly)) << path.toStdString();
  return file.readAll();
}

QJsonObject builtinStudy(const QString& name) {
  const Outcome shown = koopinv({QStringLiteral("studies"), QStringLiteral("show"), name});
  EXPECT_EQ(shown.exitCode, 0);
  return parseObject(shown.out);
}

/// Writes `study` to a file in `dir` and returns its path.
QString writeStudy(const QTemporaryDir& dir, const QJsonObject& study, const QString& name = QStringLiteral("study.json")) {
  const QString path = dir.filePath(name);
  QFile file(path);
  EXPECT_TRUE(file.open(QIODevice::WriteOnly));
  file.write(QJsonDocument(study).toJson());
  return path;
}

/// The value at a dotted path (objects only), for editing a study in a test.
void setPath(QJsonObject& object, const QStringList& path, const QJsonValue& value) {
  if (path.size() == 1) {
    if (value.isUndefined()) {
      object.remove(path[0]);
    } else {
      object[path[0]] = value;
    }
    return;
  }
  QJsonObject child = object[path[0]].toObject();
  setPath(child, path.mid(1), value);
  object[path[0]] = child;
}

TEST(Cli, HelpAndVersion) {
  const Outcome help = koopinv({QStringLiteral("--help")});
  EXPECT_EQ(help.exitCode, 0);
  EXPECT_TRUE(help.out.contains("Usage: koopinv COMMAND"));
  const Outcome runHelp = koopinv({QStringLiteral("run"), QStringLiteral("--help")});
  EXPECT_EQ(runHelp.exitCode, 0);
  EXPECT_TRUE(runHelp.out.contains("--seeds A-B"));
  const Outcome version = koopinv({QStringLiteral("--version")});
  EXPECT_EQ(version.exitCode, 0);
  EXPECT_TRUE(version.out.startsWith("koopinv "));
  EXPECT_TRUE(version.out.contains("Eigen 3.")) << version.out.toStdString();
  EXPECT_TRUE(version.out.contains("Qt 6.")) << version.out.toStdString();
}

// A command that draws nothing starts no GUI application: with a display platform that does
// not exist (QApplication would abort on it), it still works; a run that renders its report
// needs the platform, and so does start one.
TEST(Cli, CommandsThatDrawNothingNeedNoDisplayPlatform) {
  const auto withoutPlatform = [](const QStringList& arguments) {
    QProcess process;
    QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
    environment.insert(QStringLiteral("KOOPINV_DB"), testDirectory().filePath(QStringLiteral("platform.sqlite")));
    environment.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("no-such-platform"));
    process.setProcessEnvironment(environment);
    process.setWorkingDirectory(testDirectory().path());
    process.start(QStringLiteral(KOOPINV_BINARY), arguments);
    EXPECT_TRUE(process.waitForFinished(120000));
    return process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1;
  };
  for (const QString& command : {QStringLiteral("run paper-nominal --no-store"), QStringLiteral("run paper-nominal --no-report"),
                                 QStringLiteral("run paper-nominal --check"), QStringLiteral("run --help"),
                                 QStringLiteral("runs list"), QStringLiteral("studies")})
    EXPECT_EQ(withoutPlatform(command.split(QLatin1Char(' '))), 0) << command.toStdString();
  EXPECT_NE(withoutPlatform({QStringLiteral("run"), QStringLiteral("paper-nominal")}), 0);  // it draws: the platform is needed
}

TEST(Cli, ABareKoopinvPrintsTheHelpAndHelpOfACommandIsItsHelp) {
  const Outcome bare = koopinv({});
  EXPECT_EQ(bare.exitCode, 2);
  EXPECT_TRUE(bare.out.isEmpty());
  const Outcome help = koopinv({QStringLiteral("--help")});
  ASSERT_EQ(help.exitCode, 0);
  EXPECT_EQ(bare.err, "koopinv: error: expected a command\n\n" + help.out);
  EXPECT_EQ(koopinv({QStringLiteral("help")}).out, help.out);
  for (const char* command : {"run", "runs", "report", "compare", "db", "studies", "design", "simulate-rig", "identify", "feedforward"}) {
    const Outcome viaHelp = koopinv({QStringLiteral("help"), QString::fromLatin1(command)});
    const Outcome viaOption = koopinv({QString::fromLatin1(command), QStringLiteral("--help")});
    EXPECT_EQ(viaHelp.exitCode, 0) << command;
    EXPECT_EQ(viaHelp.out, viaOption.out) << command;
    EXPECT_TRUE(viaHelp.out.startsWith("Usage: koopinv " + QByteArray(command))) << command << ": " << viaHelp.out.toStdString();
  }
  const Outcome unknown = koopinv({QStringLiteral("help"), QStringLiteral("fly")});
  EXPECT_EQ(unknown.exitCode, 2);
  EXPECT_TRUE(unknown.err.contains("help: unknown command 'fly' (expected run, runs, report, compare, db, studies, design, simulate-rig, "
                                   "identify, feedforward or plot)"))
      << unknown.err.toStdString();
}

TEST(Cli, CheckWritesTheResolvedStudyAloneOnStdoutAStudyFileThatReplaysTheRun) {
  const Outcome check = koopinv({QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--check")});
  ASSERT_EQ(check.exitCode, 0) << check.err.toStdString();
  EXPECT_TRUE(check.err.contains("paper-nominal (built-in): valid, 1 case(s)\n")) << check.err.toStdString();
  EXPECT_TRUE(check.err.contains("cost (")) << check.err.toStdString();
  QJsonParseError error;
  const QJsonDocument document = QJsonDocument::fromJson(check.out, &error);
  ASSERT_EQ(error.error, QJsonParseError::NoError) << "stdout is not one JSON document: " << check.out.left(200).toStdString();
  ASSERT_TRUE(document.isObject());
  const QString file = testDirectory().filePath(QStringLiteral("resolved-paper-nominal.json"));
  QFile out(file);
  ASSERT_TRUE(out.open(QIODevice::WriteOnly));
  out.write(check.out);
  out.close();
  const auto kOf = [](const Outcome& run) -> QJsonValue {
    EXPECT_EQ(run.exitCode, 0) << run.err.toStdString();
    const QJsonObject document = parseObject(run.out);
    const QJsonArray runs = document.value(QStringLiteral("runs")).toArray();
    if (runs.isEmpty()) return QJsonValue();
    const QJsonArray cases = runs.first().toObject().value(QStringLiteral("cases")).toArray();
    if (cases.isEmpty()) return QJsonValue();
    return cases.first().toObject().value(QStringLiteral("K"));
  };
  const QJsonValue replayed = kOf(koopinv({QStringLiteral("run"), file, QStringLiteral("--no-store"), QStringLiteral("--json")}));
  const QJsonValue original = kOf(koopinv({QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--no-store"), QStringLiteral("--json")}));
  ASSERT_TRUE(original.isArray());
  EXPECT_EQ(replayed, original);
  // Several studies: their documents in order, and nothing else.
  const Outcome three = koopinv({QStringLiteral("run"), QStringLiteral("paper"), QStringLiteral("--check")});
  ASSERT_EQ(three.exitCode, 0);
  EXPECT_EQ(three.out.count("\n{\n") + (three.out.startsWith("{\n") ? 1 : 0), 3) << three.out.left(300).toStdString();
}

TEST(Cli, StudiesListsTheBuiltInStudiesAndShowPrintsTheFile) {
  const Outcome list = koopinv({QStringLiteral("studies"), QStringLiteral("--json")});
  ASSERT_EQ(list.exitCode, 0);
  QStringList names;
  for (const QJsonValue& s : parseObject(list.out)[QStringLiteral("studies")].toArray())
    names << s.toObject()[QStringLiteral("name")].toString();
  for (const char* name : {"paper", "paper-nominal", "paper-disturbed", "paper-monte-carlo"})
    EXPECT_TRUE(names.contains(QString::fromLatin1(name))) << name;

  const Outcome shown = koopinv({QStringLiteral("studies"), QStringLiteral("show"), QStringLiteral("paper-disturbed")});
  ASSERT_EQ(shown.exitCode, 0);
  EXPECT_EQ(shown.out, readFile(QStringLiteral(KOOPINV_SOURCE_DIR "/assets/studies/paper-disturbed.json")));
}

TEST(Cli, RunJsonReportsThePaperNominalResult) {
  const Outcome run = koopinv({QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--json")});
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const QJsonArray runs = parseObject(run.out)[QStringLiteral("runs")].toArray();
  ASSERT_EQ(runs.size(), 1);
  const QJsonObject r = runs[0].toObject();
  EXPECT_EQ(r[QStringLiteral("study")].toString(), QStringLiteral("paper-nominal"));
  EXPECT_EQ(r[QStringLiteral("seed")].toInt(), 1);
  EXPECT_EQ(r[QStringLiteral("status")].toString(), QStringLiteral("ok"));
  const QJsonObject c = r[QStringLiteral("cases")].toArray()[0].toObject();
  EXPECT_EQ(c[QStringLiteral("label")].toString(), QStringLiteral("default"));
  EXPECT_EQ(c[QStringLiteral("method")].toString(), QStringLiteral("koopman"));
  EXPECT_EQ(c[QStringLiteral("status")].toString(), QStringLiteral("ok"));
  EXPECT_EQ(c[QStringLiteral("K")].toArray().size(), 42);
  EXPECT_EQ(c[QStringLiteral("singular_values")].toArray().size(), 42);
  EXPECT_EQ(c[QStringLiteral("rank")].toInt(), 2);  // y_d is one sinusoid
  EXPECT_DOUBLE_EQ(c[QStringLiteral("threshold")].toDouble(), 1e-8);
  EXPECT_TRUE(c[QStringLiteral("residual")].isDouble());
  const QJsonObject m = c[QStringLiteral("metrics")].toObject();
  for (const char* name : {"max_abs_error", "rms_error", "clean_max_abs_error", "clean_rms_error",
                           "sample_max_abs_error"})
    EXPECT_TRUE(m[QString::fromLatin1(name)].isDouble()) << name;
  EXPECT_LE(m[QStringLiteral("max_abs_error")].toDouble(), 1e-8);  // acceptance bound
}

TEST(Cli, TextSummaryNamesPlantRankAndMetrics) {
  const Outcome run = koopinv({QStringLiteral("run"), QStringLiteral("paper-disturbed")});
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  EXPECT_TRUE(run.out.contains("relative degree 2"));
  EXPECT_TRUE(run.out.contains("right half plane: 1"));
  EXPECT_TRUE(run.out.contains("rank 42 of 42"));
  EXPECT_TRUE(run.out.contains("sample_max_abs_error"));
}

TEST(Cli, ResultsAreBitIdenticalOnOneAndTwoThreads) {
  const QStringList base{QStringLiteral("run"), QStringLiteral("paper"), QStringLiteral("--seeds"),
                         QStringLiteral("1-3"), QStringLiteral("--json"), QStringLiteral("--no-store")};
  const Outcome one = koopinv(base + QStringList{QStringLiteral("--threads"), QStringLiteral("1")});
  const Outcome two = koopinv(base + QStringList{QStringLiteral("--threads"), QStringLiteral("2")});
  ASSERT_EQ(one.exitCode, 0) << one.err.toStdString();
  ASSERT_EQ(two.exitCode, 0) << two.err.toStdString();
  EXPECT_EQ(one.out, two.out);  // doubles are printed round-trip, so equal text is equal bits
  EXPECT_EQ(parseObject(one.out)[QStringLiteral("runs")].toArray().size(), 9);
}

TEST(Cli, SeedChangesTheDisturbedResultAndIsReported) {
  const Outcome a = koopinv({QStringLiteral("run"), QStringLiteral("paper-disturbed"), QStringLiteral("--seed"), QStringLiteral("7"), QStringLiteral("--json")});
  const Outcome b = koopinv({QStringLiteral("run"), QStringLiteral("paper-disturbed"), QStringLiteral("--seed"), QStringLiteral("8"), QStringLiteral("--json")});
  ASSERT_EQ(a.exitCode, 0);
  ASSERT_EQ(b.exitCode, 0);
  EXPECT_EQ(parseObject(a.out)[QStringLiteral("runs")].toArray()[0].toObject()[QStringLiteral("seed")].toInt(), 7);
  EXPECT_NE(a.out, b.out);
}

TEST(Cli, CheckPrintsTheResolvedStudyWithoutRunning) {
  const Outcome check = koopinv({QStringLiteral("run"), QStringLiteral("paper-monte-carlo"), QStringLiteral("--check"), QStringLiteral("--json")});
  ASSERT_EQ(check.exitCode, 0) << check.err.toStdString();
  const QJsonObject study = parseObject(check.out)[QStringLiteral("studies")].toArray()[0].toObject();
  EXPECT_EQ(study[QStringLiteral("name")].toString(), QStringLiteral("paper-monte-carlo"));
  EXPECT_EQ(study[QStringLiteral("cases")].toArray().size(), 3);
  EXPECT_FALSE(check.out.contains("\"runs\""));
  // The resolved study is itself a valid study file that runs to the same numbers.
  QTemporaryDir dir;
  const QString path = writeStudy(dir, study);
  const Outcome fromResolved = koopinv({QStringLiteral("run"), path, QStringLiteral("--json"), QStringLiteral("--no-store")});
  const Outcome fromBuiltin = koopinv({QStringLiteral("run"), QStringLiteral("paper-monte-carlo"), QStringLiteral("--json"), QStringLiteral("--no-store")});
  ASSERT_EQ(fromResolved.exitCode, 0) << fromResolved.err.toStdString();
  EXPECT_EQ(fromResolved.out, fromBuiltin.out);
}

TEST(Cli, ADivergingCaseIsAnOutcomeNotACrash) {
  QJsonObject study = builtinStudy(QStringLiteral("paper-nominal"));
  // A bound below the input's size: the run stops at once and is reported as diverged.
  setPath(study, {QStringLiteral("tracking"), QStringLiteral("divergence_bound")}, 1e-3);
  QTemporaryDir dir;
  const Outcome run = koopinv({QStringLiteral("run"), writeStudy(dir, study), QStringLiteral("--json")});
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const QJsonObject c = parseObject(run.out)[QStringLiteral("runs")].toArray()[0].toObject()[QStringLiteral("cases")].toArray()[0].toObject();
  EXPECT_EQ(c[QStringLiteral("status")].toString(), QStringLiteral("diverged"));
  EXPECT_TRUE(c[QStringLiteral("metrics")].isNull());
  EXPECT_TRUE(c[QStringLiteral("diverged_at")].isDouble());
}

TEST(Cli, GeneralizationStoresOneEntryPerCaseAndReferenceWithBaselinesAsNulls) {
  const Outcome run = koopinv({QStringLiteral("run"), QStringLiteral("generalization"), QStringLiteral("--json"),
                               QStringLiteral("--no-report")});
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const QJsonObject r = parseObject(run.out)[QStringLiteral("runs")].toArray()[0].toObject();
  const QJsonArray cases = r[QStringLiteral("cases")].toArray();
  ASSERT_EQ(cases.size(), 27);  // 9 cases x 3 test references
  QJsonObject stable, causal, shifted, ridge;
  for (const QJsonValue& v : cases) {
    const QJsonObject c = v.toObject();
    EXPECT_EQ(c[QStringLiteral("label")].toString(),
              c[QStringLiteral("case")].toString() + QStringLiteral(" / ") + c[QStringLiteral("reference")].toString());
    const QString label = c[QStringLiteral("label")].toString();
    if (label == QStringLiteral("stable inverse / smooth step")) stable = c;
    if (label == QStringLiteral("causal inverse / smooth step")) causal = c;
    if (label == QStringLiteral("multisine shifted / smooth step")) shifted = c;
    if (label == QStringLiteral("ridge gcv 5% noise / fast step")) ridge = c;
  }
  EXPECT_EQ(stable[QStringLiteral("method")].toString(), QStringLiteral("stable-inverse"));
  for (const char* key : {"K", "rank", "threshold", "singular_values", "residual", "design", "lambda"})
    EXPECT_TRUE(stable[QLatin1String(key)].isNull()) << key;
  EXPECT_EQ(stable[QStringLiteral("experiments")].toInt(), 0);
  EXPECT_LE(stable[QStringLiteral("metrics")][QStringLiteral("max_abs_error")].toDouble(), 1e-5);
  EXPECT_EQ(causal[QStringLiteral("status")].toString(), QStringLiteral("diverged"));
  EXPECT_TRUE(causal[QStringLiteral("metrics")].isNull());
  EXPECT_EQ(shifted[QStringLiteral("design")].toString(), QStringLiteral("shifted"));
  EXPECT_EQ(shifted[QStringLiteral("experiments")].toInt(), 3);
  EXPECT_GT(ridge[QStringLiteral("lambda")].toDouble(), 0.0);

  // Stored, and browsable: runs show names the entries, the baselines and the designs.
  const QString id = QString::number(r[QStringLiteral("run_id")].toInteger());
  const Outcome show = koopinv({QStringLiteral("runs"), QStringLiteral("show"), id});
  ASSERT_EQ(show.exitCode, 0) << show.err.toStdString();
  EXPECT_TRUE(show.out.contains("case causal inverse / multisine {\"method\":\"causal-inverse\"}: causal-inverse, diverged "
                                "(model-based baseline, no identification)"))
      << show.out.toStdString();
  EXPECT_TRUE(show.out.contains("multisine shifted / smooth step")) << show.out.toStdString();
  EXPECT_TRUE(show.out.contains("shifted design, 3 experiments")) << show.out.toStdString();
  EXPECT_TRUE(show.out.contains("ridge lambda")) << show.out.toStdString();
}

TEST(Cli, AStudysSeedsGiveOneRunEachUnlessASeedIsAsked) {
  QJsonObject study = builtinStudy(QStringLiteral("paper-disturbed"));
  study.remove(QStringLiteral("seed"));
  study[QStringLiteral("seeds")] = QJsonArray{4, 2};
  QTemporaryDir dir;
  const QString path = writeStudy(dir, study);
  const Outcome both = koopinv({QStringLiteral("run"), path, QStringLiteral("--json"), QStringLiteral("--no-store")});
  ASSERT_EQ(both.exitCode, 0) << both.err.toStdString();
  const QJsonArray runs = parseObject(both.out)[QStringLiteral("runs")].toArray();
  ASSERT_EQ(runs.size(), 2);
  EXPECT_EQ(runs[0].toObject()[QStringLiteral("seed")].toInt(), 4);
  EXPECT_EQ(runs[1].toObject()[QStringLiteral("seed")].toInt(), 2);
  const Outcome one = koopinv({QStringLiteral("run"), path, QStringLiteral("--seed"), QStringLiteral("9"), QStringLiteral("--json"),
                               QStringLiteral("--no-store")});
  ASSERT_EQ(parseObject(one.out)[QStringLiteral("runs")].toArray().size(), 1);
}

TEST(Cli, MinimumPhasePlantRunsWithAWarning) {
  QJsonObject study = builtinStudy(QStringLiteral("paper-nominal"));
  // (s + 1)(s + 2) / ((s + 0.5)(s + 1)(s^2 + 2 s + 2)): no right-half-plane zero.
  QJsonObject plant{{QStringLiteral("numerator"), QJsonArray{1, 3, 2}},
                    {QStringLiteral("denominator"), QJsonArray{1, 3.5, 5.5, 4, 1}}};
  study[QStringLiteral("plant")] = plant;
  QTemporaryDir dir;
  const Outcome run = koopinv({QStringLiteral("run"), writeStudy(dir, study), QStringLiteral("--json")});
  EXPECT_EQ(run.exitCode, 0) << run.err.toStdString();
  EXPECT_TRUE(run.err.contains("warning")) << run.err.toStdString();
  EXPECT_TRUE(run.err.contains("minimum phase")) << run.err.toStdString();
}

/// One row of the table of bad inputs (docs/study-files.md): what is wrong, how to make it, the message.
struct BadInput {
  const char* name;
  std::function<QStringList(const QTemporaryDir&)> arguments;
  const char* message;
};

QStringList withStudy(const QTemporaryDir& dir, const std::function<void(QJsonObject&)>& edit) {
  QJsonObject study = builtinStudy(QStringLiteral("paper-disturbed"));
  edit(study);
  return {QStringLiteral("run"), writeStudy(dir, study)};
}

const std::vector<BadInput>& badInputs() {
  static const std::vector<BadInput> rows = {
      {"unknown command", [](const QTemporaryDir&) { return QStringList{QStringLiteral("fly")}; },
       "unknown command 'fly' (expected run, runs, report, compare, db, studies, design, simulate-rig, identify, feedforward or plot)"},
      {"unknown command close to one", [](const QTemporaryDir&) { return QStringList{QStringLiteral("rn")}; },
       "unknown command 'rn'; did you mean 'run'? (expected run, runs, report, compare, db, studies, design, simulate-rig, identify, feedforward or plot)"},
      {"runs command close to one", [](const QTemporaryDir&) { return QStringList{QStringLiteral("runs"), QStringLiteral("lst")}; },
       "runs: unknown command 'lst'; did you mean 'list'? (expected list, show, diff, export or delete)"},
      {"db command close to one", [](const QTemporaryDir&) { return QStringList{QStringLiteral("db"), QStringLiteral("chek")}; },
       "db: expected 'check' or 'merge', got 'chek'; did you mean 'check'?"},
      {"built-in study close to one",
       [](const QTemporaryDir&) { return QStringList{QStringLiteral("studies"), QStringLiteral("show"), QStringLiteral("paper-nomnal")}; },
       "studies show: no built-in study named 'paper-nomnal'; did you mean 'paper-nominal'?"},
      {"no command", [](const QTemporaryDir&) { return QStringList{}; }, "expected a command"},
      {"seeds not a range", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("--seeds"), QStringLiteral("1..3")}; },
       "--seeds: expected a range A-B of non-negative integers, got '1..3'"},
      {"studies show unknown", [](const QTemporaryDir&) { return QStringList{QStringLiteral("studies"), QStringLiteral("show"), QStringLiteral("x")}; },
       "studies show: no built-in study named 'x' (built-in studies: generalization, generalization-n40, noise-sweep, paper-disturbed, paper-monte-carlo, paper-nominal, paper-sweep, template-transfer-function)"},
      {"unknown option", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("--fast")}; },
       "unknown option '--fast'"},
      {"unknown option close to one", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("--no-stor")}; },
       "unknown option '--no-stor'; did you mean '--no-store'?"},
      {"long option with one dash", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("-seed"), QStringLiteral("3")}; },
       "unknown option '-seed'; did you mean '--seed'?"},
      {"missing option value", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("--seed")}; },
       "Missing value after '--seed'."},
      {"negative seed", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("--seed"), QStringLiteral("-3")}; },
       "--seed: expected a non-negative integer, got '-3'"},
      {"bad seed range", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("--seeds"), QStringLiteral("5-2")}; },
       "--seeds: expected A <= B and at most 100000 seeds, got '5-2'"},
      {"seed and seeds", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("--seed"), QStringLiteral("1"), QStringLiteral("--seeds"), QStringLiteral("1-2")}; },
       "--seed and --seeds: expected one of them, got both"},
      {"zero threads", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("--threads"), QStringLiteral("0")}; },
       "--threads: expected an integer from 1 to 1024, got '0'"},
      {"json and jsonl", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("--json"), QStringLiteral("--jsonl")}; },
       "--json and --jsonl: expected one of them, got both"},
      {"shard out of range", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("--shard"), QStringLiteral("5/4")}; },
       "--shard: expected I/N with 1 <= I <= N (at most 999999), got '5/4'"},
      {"shard without db", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("--shard"), QStringLiteral("1/4")}; },
       "--shard: expected --db PATH, the shard's own database file"},
      {"resume without store", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("--resume"), QStringLiteral("--no-store")}; },
       "--resume: expected runs to be stored, got --no-store"},
      {"unknown study", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("no-such-study")}; },
       "study: no built-in study or file named 'no-such-study' (built-in studies: generalization, generalization-n40, noise-sweep, paper, paper-disturbed, paper-monte-carlo, paper-nominal, paper-sweep, template-transfer-function)"},
      {"study name close to a built-in one", [](const QTemporaryDir&) { return QStringList{QStringLiteral("run"), QStringLiteral("paper-nomnal")}; },
       "study: no built-in study or file named 'paper-nomnal'; did you mean 'paper-nominal'? (built-in studies: generalization, generalization-n40, noise-sweep, paper, paper-disturbed, paper-monte-carlo, paper-nominal, paper-sweep, template-transfer-function)"},
      {"invalid JSON", [](const QTemporaryDir& dir) {
         const QString path = dir.filePath(QStringLiteral("broken.json"));
         QFile file(path);
         EXPECT_TRUE(file.open(QIODevice::WriteOnly));
         file.write("{\"name\": ");
         return QStringList{QStringLiteral("run"), path};
       },
       "not valid JSON at line 1, column"},
      {"duplicate key", [](const QTemporaryDir& dir) {
         const QString path = dir.filePath(QStringLiteral("study.json"));
         QFile file(path);
         EXPECT_TRUE(file.open(QIODevice::WriteOnly));
         file.write(R"({"plant": {"A": [[-1]], "A": [[-2]]}})");
         return QStringList{QStringLiteral("run"), path};
       },
       "study.json: plant: duplicate key \"A\" at line 1, column 25 (the first at line 1, column 12)"},
      {"schema not a string", [](const QTemporaryDir& dir) {
         return withStudy(dir, [](QJsonObject& s) { s[QStringLiteral("$schema")] = 3; });
       },
       "$schema: expected a string (the URI of a JSON Schema), got 3"},
      {"misspelled key", [](const QTemporaryDir& dir) {
         return withStudy(dir, [](QJsonObject& s) {
           QJsonObject identification = s[QStringLiteral("identification")].toObject();
           identification[QStringLiteral("sample")] = identification.take(QStringLiteral("samples"));
           s[QStringLiteral("identification")] = identification;
         });
       },
       "identification.sample: unknown key; did you mean \"samples\"? (expected one of reference, design, settle, derivatives, samples, repetitions, disturbance, rank_threshold, regularisation)"},
      {"key with a dash", [](const QTemporaryDir& dir) {
         return withStudy(dir, [](QJsonObject& s) { setPath(s, {QStringLiteral("simulation"), QStringLiteral("identify-with")}, QStringLiteral("zoh")); });
       },
       "simulation.identify-with: unknown key; did you mean \"identify_with\"? (expected one of step, identify_with, track_with)"},
      {"sweep key not a case field", [](const QTemporaryDir& dir) {
         return withStudy(dir, [](QJsonObject& s) { s[QStringLiteral("sweep")] = QJsonObject{{QStringLiteral("operatr.N"), QJsonArray{10, 20}}}; });
       },
       "sweep[\"operatr.N\"]: expected a case field such as operator.N (one of method, plant, relative_degree, reference, operator, simulation, identification, tracking, then its keys), got \"operatr.N\"; did you mean \"operator.N\"?"},
      {"negative sample count", [](const QTemporaryDir& dir) {
         return withStudy(dir, [](QJsonObject& s) { setPath(s, {QStringLiteral("identification"), QStringLiteral("samples"), QStringLiteral("count")}, -3); });
       },
       "identification.samples.count: expected a positive integer, got -3"},
      {"missing operator", [](const QTemporaryDir& dir) {
         return withStudy(dir, [](QJsonObject& s) { s.remove(QStringLiteral("operator")); });
       },
       "operator: required field is missing (expected an object)"},
      {"unknown key", [](const QTemporaryDir& dir) {
         return withStudy(dir, [](QJsonObject& s) { setPath(s, {QStringLiteral("tracking"), QStringLiteral("horizn")}, 100); });
       },
       "tracking.horizn: unknown key; did you mean \"horizon\"? (expected one of horizon, divergence_bound, disturbance, window, references)"},
      {"dt off the grid", [](const QTemporaryDir& dir) {
         return withStudy(dir, [](QJsonObject& s) { setPath(s, {QStringLiteral("operator"), QStringLiteral("dt")}, 0.505); });
       },
       "operator.dt: expected a whole multiple of simulation.step (0.01), got 0.505"},
      {"wrong relative degree", [](const QTemporaryDir& dir) {
         return withStudy(dir, [](QJsonObject& s) { s[QStringLiteral("relative_degree")] = 3; });
       },
       "relative_degree: expected 2 (the relative degree computed from the plant), got 3"},
      {"unstable plant", [](const QTemporaryDir& dir) {
         return withStudy(dir, [](QJsonObject& s) {
           // 1 / (s - 1): a pole at +1
           s[QStringLiteral("plant")] = QJsonObject{{QStringLiteral("numerator"), QJsonArray{1}},
                                                   {QStringLiteral("denominator"), QJsonArray{1, -1}}};
           s[QStringLiteral("relative_degree")] = 1;
         });
       },
       "plant: expected all poles in the open left half plane (a stable plant), got a pole at 1"},
      {"unknown reference kind", [](const QTemporaryDir& dir) {
         return withStudy(dir, [](QJsonObject& s) { setPath(s, {QStringLiteral("reference"), QStringLiteral("kind")}, QStringLiteral("cosine")); });
       },
       "reference.kind: expected one of sine, multisine, schroeder-multisine, smooth-step, got \"cosine\""},
      {"duplicate case label", [](const QTemporaryDir& dir) {
         return withStudy(dir, [](QJsonObject& s) {
           s[QStringLiteral("cases")] = QJsonArray{QJsonObject{{QStringLiteral("label"), QStringLiteral("a")}},
                                                   QJsonObject{{QStringLiteral("label"), QStringLiteral("b")}},
                                                   QJsonObject{{QStringLiteral("label"), QStringLiteral("a")}}};
         });
       },
       "cases[2].label: expected a unique label (cases[0] has it too), got \"a\""},
      {"bad case override", [](const QTemporaryDir& dir) {
         return withStudy(dir, [](QJsonObject& s) {
           s[QStringLiteral("cases")] = QJsonArray{
               QJsonObject{{QStringLiteral("label"), QStringLiteral("a")}},
               QJsonObject{{QStringLiteral("label"), QStringLiteral("b")},
                           {QStringLiteral("identification"), QJsonObject{{QStringLiteral("repetitions"), 0}}}}};
         });
       },
       "cases[1].identification.repetitions: expected a positive integer, got 0"},
  };
  return rows;
}

class BadInputTest : public ::testing::TestWithParam<std::size_t> {};

TEST_P(BadInputTest, GetsItsMessageAndExitCode2AndDoesNothingElse) {
  const BadInput& row = badInputs()[GetParam()];
  QTemporaryDir dir;
  const Outcome outcome = koopinv(row.arguments(dir));
  EXPECT_EQ(outcome.exitCode, 2) << row.name;
  EXPECT_TRUE(outcome.err.contains(row.message)) << row.name << ": " << outcome.err.toStdString();
  EXPECT_TRUE(outcome.out.isEmpty()) << row.name << ": " << outcome.out.toStdString();
  // The table of bad input (docs/study-files.md) documents every row with the same message.
  static const QByteArray readme = readFile(QStringLiteral(KOOPINV_SOURCE_DIR "/docs/study-files.md"));
  QByteArray documented = QByteArray(row.message);
  documented.replace("|", "\\|");
  EXPECT_TRUE(readme.contains(documented)) << row.name << ": docs/study-files.md lacks `" << row.message << "`";
}

INSTANTIATE_TEST_SUITE_P(Documented, BadInputTest, ::testing::Range<std::size_t>(0, badInputs().size()),
                         [](const auto& info) {
                           std::string name = badInputs()[info.param].name;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
