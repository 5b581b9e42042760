// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/store/run_database.h"

#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <QJsonDocument>
#include <QStringList>
#include <QTimeZone>

#include <sqlite3.h>

#include "common/errors.h"
#include "common/float64_bytes.h"

namespace koopinv::app {
namespace {

/// The ridge trade-off as series of its case.
struct PathField {
  const char* name;
  std::vector<double> RegularisationPath::*values;
};
constexpr std::array<PathField, 4> kPathSeries{{
    {"ridge.lambda", &RegularisationPath::lambda},
    {"ridge.criterion", &RegularisationPath::criterion},
    {"ridge.residual", &RegularisationPath::residual},
    {"ridge.norm", &RegularisationPath::norm},
}};

const QString kIso = QStringLiteral("yyyy-MM-ddTHH:mm:ss.zzzZ");

QString isoText(const QDateTime& time) { return time.toUTC().toString(kIso); }

QDateTime fromIso(const QString& text) {
  QDateTime time = QDateTime::fromString(text, kIso);
  time.setTimeSpec(Qt::UTC);
  return time;
}

QByteArray encode(const Eigen::Ref<const Eigen::RowVectorXd>& values) {
  return QByteArray::fromStdString(float64Bytes(values));
}

Eigen::RowVectorXd decode(const QByteArray& bytes, std::int64_t count) {
  if (bytes.size() != count * 8) throw DatabaseError("a stored series has the wrong length", SQLITE_CORRUPT);
  return fromFloat64Bytes(bytes.constData(), static_cast<std::size_t>(bytes.size()));
}

QString objectText(const QJsonObject& object) {
  return QString::fromUtf8(QJsonDocument(object).toJson(QJsonDocument::Compact));
}

QJsonObject objectFromText(const QString& text) { return QJsonDocument::fromJson(text.toUtf8()).object(); }

/// A database problem the user can act on: InputError (exit code 2) naming the file.
[[noreturn]] void refuse(const QString& path, const QString& reason) { throw InputError(path, reason); }

/// The provenance of runs read from `select`, columns `first`... in the order started_at,
/// finished_at, wall_seconds, compute_seconds, threads, command, code_version, code_dirty,
/// eigen_version, qt_version, sqlite_version, compiler, host.
RunProvenance readProvenance(const Statement& select, int first) {
  RunProvenance p;
  p.started = fromIso(select.text(first));
  p.finished = fromIso(select.text(first + 1));
  p.wallSeconds = select.real(first + 2);
  p.computeSeconds = select.real(first + 3);
  p.threads = static_cast<int>(select.integer(first + 4));
  p.command = select.text(first + 5);
  p.codeVersion = select.text(first + 6);
  p.codeDirty = select.integer(first + 7) != 0;
  p.eigenVersion = select.text(first + 8);
  p.qtVersion = select.text(first + 9);
  p.sqliteVersion = select.text(first + 10);
  p.compiler = select.text(first + 11);
  p.host = select.text(first + 12);
  return p;
}

}  // namespace

std::int64_t RunDatabase::storeRun(const StoredRun& run) {
  Transaction transaction(*connection_);
  checkStoring(false);  // a shard process may have been first
  const std::int64_t id = insertRun(run, nullptr);
  transaction.commit();
  return id;
}

std::vector<std::int64_t> RunDatabase::storeRuns(const std::function<std::optional<StoredRun>()>& next) {
  Transaction transaction(*connection_);
  checkStoring(false);
  std::vector<std::int64_t> ids;
  for (std::optional<StoredRun> run = next(); run; run = next()) ids.push_back(insertRun(*run, nullptr));
  transaction.commit();
  return ids;
}

std::int64_t RunDatabase::storePart(const RunPart& part) {
  // What storedPart makes; anything else is a defect of the caller, not of user input.
  if (part.positions.size() != part.run.cases.size())
    throw std::invalid_argument("storePart: expected one position per entry");
  for (std::size_t i = 0; i < part.positions.size(); ++i)
    if (part.positions[i] < 0 || part.positions[i] >= part.entryCount || (i > 0 && part.positions[i] <= part.positions[i - 1]))
      throw std::invalid_argument("storePart: expected increasing positions below the entry count");
  if (part.shardCount < 1 || part.shardIndex < 1 || part.shardIndex > part.shardCount)
    throw std::invalid_argument("storePart: expected a shard I/N with 1 <= I <= N");
  Connection& db = *connection_;
  Transaction transaction(db);
  checkStoring(true);  // a process storing runs may have been first
  const std::int64_t id = insertRun(part.run, &part.positions);
  db.prepare("INSERT INTO parts (run_id, shard_index, shard_count, entry_count) VALUES (?1, ?2, ?3, ?4)")
      .bind(1, id)
      .bind(2, static_cast<std::int64_t>(part.shardIndex))
      .bind(3, static_cast<std::int64_t>(part.shardCount))
      .bind(4, part.entryCount)
      .run();
  transaction.commit();
  return id;
}

std::optional<std::int64_t> RunDatabase::findRun(const QJsonObject& studyDocument, std::uint64_t seed,
                                                 const QString& codeVersion) {
  Statement select = connection_->prepare(
      "SELECT max(r.id) FROM runs r WHERE r.study_document = ?1 AND r.seed = ?2 AND r.code_version = ?3 "
      "AND NOT EXISTS (SELECT 1 FROM parts p WHERE p.run_id = r.id)");
  select.bind(1, objectText(studyDocument)).bind(2, static_cast<std::int64_t>(seed)).bind(3, codeVersion);
  select.step();
  if (select.isNull(0)) return std::nullopt;
  return select.integer(0);
}

std::optional<std::int64_t> RunDatabase::findPart(const QJsonObject& studyDocument, std::uint64_t seed,
                                                  const QString& codeVersion, int shardIndex, int shardCount) {
  Statement select = connection_->prepare(
      "SELECT max(r.id) FROM runs r JOIN parts p ON p.run_id = r.id WHERE r.study_document = ?1 AND r.seed = ?2 "
      "AND r.code_version = ?3 AND p.shard_index = ?4 AND p.shard_count = ?5");
  select.bind(1, objectText(studyDocument))
      .bind(2, static_cast<std::int64_t>(seed))
      .bind(3, codeVersion)
      .bind(4, static_cast<std::int64_t>(shardIndex))
      .bind(5, static_cast<std::int64_t>(shardCount));
  select.step();
  if (select.isNull(0)) return std::nullopt;
  return select.integer(0);
}

std::int64_t RunDatabase::insertRun(const StoredRun& run, const std::vector<std::int64_t>* positions) {
  Connection& db = *connection_;
  const RunProvenance& p = run.provenance;
  Statement insertRun = db.prepare(
        "INSERT INTO runs (study, study_document, source, seed, status, started_at, finished_at, "
        "wall_seconds, compute_seconds, threads, command, code_version, code_dirty, eigen_version, "
        "qt_version, sqlite_version, compiler, host, measurement, merged_from) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20)");
  insertRun.bind(1, run.study)
      .bind(2, objectText(run.document))
      .bind(3, run.source)
      .bind(4, static_cast<std::int64_t>(run.seed))
      .bind(5, run.status)
      .bind(6, isoText(p.started))
      .bind(7, isoText(p.finished))
      .bind(8, p.wallSeconds)
      .bind(9, p.computeSeconds)
      .bind(10, static_cast<std::int64_t>(p.threads))
      .bind(11, p.command)
      .bind(12, p.codeVersion)
      .bind(13, static_cast<std::int64_t>(p.codeDirty))
      .bind(14, p.eigenVersion)
      .bind(15, p.qtVersion)
      .bind(16, p.sqliteVersion)
      .bind(17, p.compiler)
      .bind(18, p.host);
  if (run.measurement.isEmpty()) {
    insertRun.bindNull(19);
  } else {
    insertRun.bind(19, objectText(run.measurement));
  }
  if (run.mergedFrom > 0) {
    insertRun.bind(20, static_cast<std::int64_t>(run.mergedFrom));
  } else {
    insertRun.bindNull(20);
  }
  insertRun.run();
  const std::int64_t runId = db.lastInsertId();

  Statement insertCase = db.prepare(
      "INSERT INTO cases (run_id, position, label, overrides, method, status, experiments, rank, "
      "threshold, residual, K, singular_values, diverged_at, case_label, reference, design, lambda) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17)");
  Statement insertMetric = db.prepare("INSERT INTO metrics (run_id, case_id, name, value) VALUES (?1, ?2, ?3, ?4)");
  Statement insertWarning = db.prepare("INSERT INTO warnings (case_id, position, code, message) VALUES (?1, ?2, ?3, ?4)");
  Statement markUndiagnosed = db.prepare("UPDATE cases SET diagnosed = 0 WHERE id = ?1");
  Statement insertSeries = db.prepare("INSERT INTO series (case_id, name, count, data) VALUES (?1, ?2, ?3, ?4)");
  for (std::size_t i = 0; i < run.cases.size(); ++i) {
    const CaseResult& c = run.cases[i].result;
    insertCase.reset();
    insertCase.bind(1, runId)
        .bind(2, positions ? (*positions)[i] : static_cast<std::int64_t>(i))
        .bind(3, QString::fromStdString(c.label))
        .bind(4, objectText(run.cases[i].overrides))
        .bind(5, QString::fromUtf8(methodName(c.method)))
        .bind(6, QString::fromUtf8(statusName(c.status)))
        .bind(7, static_cast<std::int64_t>(c.experiments))
        .bind(14, QString::fromStdString(c.caseLabel));
    if (c.method == Method::koopman) {
      insertCase.bind(8, static_cast<std::int64_t>(c.fit.rank))
          .bind(9, c.fit.threshold)
          .bind(10, c.fit.residual)
          .bind(11, encode(c.fit.K.transpose()))
          .bind(12, encode(c.fit.singularValues.transpose()))
          .bind(16, QString::fromUtf8(designName(c.design)));
    } else {
      for (const int column : {8, 9, 10, 11, 12, 16}) insertCase.bindNull(column);
    }
    if (c.tracking.diverged) {
      insertCase.bind(13, c.tracking.divergedAt);
    } else {
      insertCase.bindNull(13);
    }
    if (c.reference.empty()) {
      insertCase.bindNull(15);
    } else {
      insertCase.bind(15, QString::fromStdString(c.reference));
    }
    if (c.fit.lambda > 0.0) {
      insertCase.bind(17, c.fit.lambda);
    } else {
      insertCase.bindNull(17);
    }
    insertCase.run();
    const std::int64_t caseId = db.lastInsertId();
    if (!run.cases[i].diagnosed) {
      markUndiagnosed.reset();
      markUndiagnosed.bind(1, caseId).run();
    }
    for (std::size_t w = 0; w < c.warnings.size(); ++w) {
      insertWarning.reset();
      insertWarning.bind(1, caseId)
          .bind(2, static_cast<std::int64_t>(w))
          .bind(3, QString::fromStdString(c.warnings[w].code))
          .bind(4, QString::fromStdString(c.warnings[w].message))
          .run();
    }
    for (const MetricField& field : kTrackingMetrics) {
      insertMetric.reset();
      insertMetric.bind(1, runId).bind(2, caseId).bind(3, QLatin1String(field.name));
      if (c.tracking.metrics) {
        insertMetric.bind(4, (*c.tracking.metrics).*field.value);
      } else {
        insertMetric.bindNull(4);
      }
      insertMetric.run();
    }
    for (const SeriesField& field : kTrackingSeries) {
      const Eigen::RowVectorXd& values = c.tracking.*field.values;
      if (values.size() == 0) continue;  // not kept (store_series), or diverged at once
      insertSeries.reset();
      insertSeries.bind(1, caseId)
          .bind(2, QLatin1String(field.name))
          .bind(3, static_cast<std::int64_t>(values.size()))
          .bind(4, encode(values))
          .run();
    }
    for (const PathField& field : kPathSeries) {
      const std::vector<double>& values = c.fit.path.*field.values;
      if (values.empty()) continue;  // not regularised
      const Eigen::Map<const Eigen::RowVectorXd> row(values.data(), static_cast<Eigen::Index>(values.size()));
      insertSeries.reset();
      insertSeries.bind(1, caseId)
          .bind(2, QLatin1String(field.name))
          .bind(3, static_cast<std::int64_t>(values.size()))
          .bind(4, encode(row))
          .run();
    }
  }
  return runId;
}

std::vector<RunListing> RunDatabase::listRuns(const RunFilter& filter) {
  Connection& db = *connection_;
  Statement select = db.prepare(
      "SELECT id, started_at, study, seed, status FROM runs "
      "WHERE (?1 IS NULL OR study = ?1) AND (?2 IS NULL OR started_at >= ?2) "
      "ORDER BY started_at DESC, id DESC LIMIT ?3");
  if (filter.study) {
    select.bind(1, *filter.study);
  } else {
    select.bindNull(1);
  }
  if (filter.since) {
    select.bind(2, isoText(*filter.since));
  } else {
    select.bindNull(2);
  }
  select.bind(3, static_cast<std::int64_t>(filter.limit ? *filter.limit : -1));
  std::vector<RunListing> runs;
  while (select.step()) {
    runs.push_back({select.integer(0), fromIso(select.text(1)), select.text(2),
                    static_cast<std::uint64_t>(select.integer(3)), select.text(4), {}});
  }
  Statement headline = db.prepare(
      "SELECT c.label, m.value FROM cases c LEFT JOIN metrics m ON m.case_id = c.id AND "
      "m.name = 'max_abs_error' WHERE c.run_id = ?1 ORDER BY c.position");
  for (RunListing& run : runs) {
    headline.reset();
    headline.bind(1, run.id);
    while (headline.step()) run.headline.emplace_back(headline.text(0), headline.real(1));
  }
  return runs;
}

bool RunDatabase::runExists(std::int64_t id) {
  Statement select = connection_->prepare("SELECT 1 FROM runs WHERE id = ?1");
  select.bind(1, id);
  return select.step();
}

StoredRun RunDatabase::loadRun(std::int64_t id, bool withSeries) { return loadStored(id, withSeries, nullptr); }

std::vector<PartListing> RunDatabase::listParts() {
  Connection& db = *connection_;
  Statement select = db.prepare(
      "SELECT r.id, r.study, r.study_document, r.source, r.seed, p.shard_index, p.shard_count, p.entry_count, "
      "r.started_at, r.finished_at, r.wall_seconds, r.compute_seconds, r.threads, r.command, r.code_version, "
      "r.code_dirty, r.eigen_version, r.qt_version, r.sqlite_version, r.compiler, r.host "
      "FROM runs r JOIN parts p ON p.run_id = r.id ORDER BY r.id");
  Statement positions = db.prepare("SELECT position FROM cases WHERE run_id = ?1 ORDER BY position");
  std::vector<PartListing> parts;
  while (select.step()) {
    PartListing part;
    part.id = select.integer(0);
    part.study = select.text(1);
    part.documentText = select.text(2);
    part.source = select.text(3);
    part.seed = static_cast<std::uint64_t>(select.integer(4));
    part.shardIndex = static_cast<int>(select.integer(5));
    part.shardCount = static_cast<int>(select.integer(6));
    part.entryCount = select.integer(7);
    part.provenance = readProvenance(select, 8);
    positions.reset();
    positions.bind(1, part.id);
    while (positions.step()) part.positions.push_back(positions.integer(0));
    parts.push_back(std::move(part));
  }
  return parts;
}

RunPart RunDatabase::loadPart(std::int64_t id, bool withSeries) {
  Statement select = connection_->prepare("SELECT shard_index, shard_count, entry_count FROM parts WHERE run_id = ?1");
  select.bind(1, id);
  if (!select.step()) refuse(QStringLiteral("part %1").arg(id), QStringLiteral("no such part in %1").arg(path_));
  RunPart part;
  part.shardIndex = static_cast<int>(select.integer(0));
  part.shardCount = static_cast<int>(select.integer(1));
  part.entryCount = select.integer(2);
  part.run = loadStored(id, withSeries, &part.positions);
  return part;
}

StoredRun RunDatabase::loadStored(std::int64_t id, bool withSeries, std::vector<std::int64_t>* positions) {
  Connection& db = *connection_;
  Statement select = db.prepare(
      "SELECT study, study_document, source, seed, status, started_at, finished_at, wall_seconds, "
      "compute_seconds, threads, command, code_version, code_dirty, eigen_version, qt_version, "
      "sqlite_version, compiler, host, measurement, merged_from FROM runs WHERE id = ?1");
  select.bind(1, id);
  if (!select.step()) refuse(QStringLiteral("run %1").arg(id), QStringLiteral("no such run in %1").arg(path_));
  StoredRun run;
  run.id = id;
  run.study = select.text(0);
  run.document = objectFromText(select.text(1));
  run.source = select.text(2);
  run.seed = static_cast<std::uint64_t>(select.integer(3));
  run.status = select.text(4);
  run.provenance = readProvenance(select, 5);
  if (!select.isNull(18)) run.measurement = objectFromText(select.text(18));
  run.mergedFrom = select.isNull(19) ? 0 : static_cast<int>(select.integer(19));

  Statement cases = db.prepare(
      "SELECT id, label, overrides, method, status, experiments, rank, threshold, residual, K, "
      "singular_values, diverged_at, case_label, reference, design, lambda, position, diagnosed FROM cases "
      "WHERE run_id = ?1 ORDER BY position");
  cases.bind(1, id);
  Statement metrics = db.prepare("SELECT name, value FROM metrics WHERE case_id = ?1");
  Statement warnings = db.prepare("SELECT code, message FROM warnings WHERE case_id = ?1 ORDER BY position");
  Statement series = db.prepare("SELECT name, count, data FROM series WHERE case_id = ?1");
  while (cases.step()) {
    StoredCase stored;
    const std::int64_t caseId = cases.integer(0);
    if (positions) positions->push_back(cases.integer(16));
    CaseResult& c = stored.result;
    c.label = cases.text(1).toStdString();
    stored.overrides = objectFromText(cases.text(2));
    const QString method = cases.text(3);
    c.method = method == QLatin1String(methodName(Method::stable_inverse))   ? Method::stable_inverse
               : method == QLatin1String(methodName(Method::causal_inverse)) ? Method::causal_inverse
                                                                             : Method::koopman;
    const QString status = cases.text(4);
    c.status = status == QLatin1String(statusName(CaseStatus::diverged))     ? CaseStatus::diverged
               : status == QLatin1String(statusName(CaseStatus::identified)) ? CaseStatus::identified
                                                                             : CaseStatus::ok;
    c.experiments = static_cast<int>(cases.integer(5));
    c.caseLabel = cases.text(12).toStdString();
    c.reference = cases.isNull(13) ? std::string() : cases.text(13).toStdString();
    c.design = cases.text(14) == QLatin1String(designName(Design::shifted)) ? Design::shifted : Design::per_basis;
    c.fit.lambda = cases.isNull(15) ? 0.0 : cases.real(15);
    if (c.method == Method::koopman) {
      c.fit.rank = static_cast<int>(cases.integer(6));
      c.fit.threshold = cases.real(7);
      c.fit.residual = cases.real(8);
      const QByteArray K = cases.blob(9), singularValues = cases.blob(10);
      c.fit.K = decode(K, K.size() / 8).transpose();
      c.fit.singularValues = decode(singularValues, singularValues.size() / 8).transpose();
    }
    c.tracking.diverged = c.status == CaseStatus::diverged;
    if (c.tracking.diverged) c.tracking.divergedAt = cases.real(11);
    stored.diagnosed = cases.integer(17) != 0;
    warnings.reset();
    warnings.bind(1, caseId);
    while (warnings.step()) c.warnings.push_back({warnings.text(0).toStdString(), warnings.text(1).toStdString()});

    metrics.reset();
    metrics.bind(1, caseId);
    TrackingMetrics values;
    while (metrics.step()) {
      const QString name = metrics.text(0);
      for (const MetricField& field : kTrackingMetrics)
        if (name == QLatin1String(field.name)) values.*field.value = metrics.real(1);
    }
    if (c.status == CaseStatus::ok) c.tracking.metrics = values;

    series.reset();
    series.bind(1, caseId);
    while (series.step()) {
      const QString name = series.text(0);
      for (const PathField& field : kPathSeries) {
        if (name != QLatin1String(field.name)) continue;
        const Eigen::RowVectorXd values = decode(series.blob(2), series.integer(1));
        c.fit.path.*field.values = std::vector<double>(values.data(), values.data() + values.size());
      }
      if (!withSeries) continue;
      for (const SeriesField& field : kTrackingSeries)
        if (name == QLatin1String(field.name)) c.tracking.*field.values = decode(series.blob(2), series.integer(1));
    }
    run.cases.push_back(std::move(stored));
  }
  return run;
}

void RunDatabase::deleteRuns(const std::vector<std::int64_t>& ids) {
  Transaction transaction(*connection_);
  for (const std::int64_t id : ids)
    if (!runExists(id)) refuse(QStringLiteral("run %1").arg(id), QStringLiteral("no such run in %1; nothing was deleted").arg(path_));
  Statement remove = connection_->prepare("DELETE FROM runs WHERE id = ?1");
  for (const std::int64_t id : ids) {
    remove.reset();
    remove.bind(1, id).run();
  }
  transaction.commit();
}

}  // namespace koopinv::app
