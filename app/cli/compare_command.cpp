// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/compare_command.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include <QCollator>
#include <QCommandLineParser>
#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonObject>
#include <QLocale>

#include "app/cli/command_line.h"
#include "common/files.h"
#include "common/json_text.h"
#include "app/cli/exit_codes.h"
#include "app/study/study_file.h"
#include "reports/compare/figure_compare.h"
#include "reports/figure_export.h"

namespace koopinv::app {
namespace {

using reports::FigureComparison;
using reports::SummaryEntry;
using reports::statusName;

const QString kCompareUsage = QStringLiteral(
    "Usage: koopinv compare REF NEW [--tolerance RMS] [--data-tolerance ABS] [--out DIR] [--json]\n"
    "       koopinv compare --update REF NEW\n"
    "\n"
    "Compares figures with their references: two PNG files, two PDF files (page by page,\n"
    "rasterised at 100 dpi) or two directories (matched by relative path: .png and .pdf figures\n"
    "and their .json sidecars; other files are listed as ignored). Per figure: the RMS of the\n"
    "pixel differences over all channels (0-255), the largest channel difference, the share of\n"
    "pixels that differ, a diff image, and, when both figures have a sidecar, whether the\n"
    "plotted data changed.\n"
    "\n"
    "Options:\n"
    "  --tolerance RMS       pixel tolerance: a figure passes when its RMS is at most RMS (default %1)\n"
    "  --data-tolerance ABS  the sidecars' series pass when max |a - b| <= ABS (default 0: exact)\n"
    "  --out DIR             the diff images and the summary page index.html (default: koopinv-compare)\n"
    "  --json                machine-readable output on stdout\n"
    "  --update              replace the references that differ or are missing in REF by the new\n"
    "                        figures and their sidecars (references missing in NEW are kept)\n"
    "  -h, --help            this help\n"
    "\n"
    "Exit codes: 0 every figure within tolerance, 1 something differs, is missing or extra,\n"
    "2 invalid input, 3 internal failure.\n");

[[noreturn]] void badInput(const QString& message) { throw InputError(QString(), message); }

QString shortest(double value) { return QString::number(value, 'g', QLocale::FloatingPointShortest); }

double nonNegativeOption(const QCommandLineParser& parser, const QString& name, double fallback, const QString& what) {
  if (!parser.isSet(name)) return fallback;
  const QString text = parser.value(name);
  bool ok = false;
  const double value = text.toDouble(&ok);
  if (!ok || !std::isfinite(value) || value < 0)
    throw UsageError{QStringLiteral("--%1: expected a non-negative number (%2), got '%3'").arg(name, what, text)};
  return value;
}

enum class InputKind { directory, png, pdf };

QString kindPhrase(InputKind kind, const QString& path) {
  switch (kind) {
    case InputKind::directory: return QStringLiteral("a directory (%1)").arg(path);
    case InputKind::png: return QStringLiteral("a PNG file (%1)").arg(path);
    case InputKind::pdf: return QStringLiteral("a PDF file (%1)").arg(path);
  }
  return path;
}

/// What REF or NEW is; throws InputError for a missing path or a file that is not a figure.
InputKind inputKind(const QString& path) {
  const QFileInfo info(path);
  if (!info.exists()) badInput(QStringLiteral("%1: no such file or directory").arg(path));
  if (info.isDir()) return InputKind::directory;
  try {
    return reports::figureKindOf(path) == reports::FigureKind::png ? InputKind::png : InputKind::pdf;
  } catch (const reports::FigureFileError& error) {
    badInput(QString::fromUtf8(error.what()));
  }
}

bool isFigure(const QString& path) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  return suffix == QStringLiteral("png") || suffix == QStringLiteral("pdf");
}

/// A path relative to a root: "sub/fig1.png".
QString joined(const QString& root, const QString& relative) { return QDir(root).filePath(relative); }

/// Sorts paths in natural order: fig2 before fig10.
void naturalSort(QStringList& paths) {
  QCollator collator{QLocale(QLocale::English)};
  collator.setNumericMode(true);
  std::sort(paths.begin(), paths.end(), [&](const QString& a, const QString& b) {
    const int order = collator.compare(a, b);
    return order != 0 ? order < 0 : a < b;
  });
}

/// Every file under `root`, relative to it, sorted; hidden files and anything inside `skip` (the
/// output folder, when it lies inside) left out.
QStringList filesUnder(const QString& root, const QString& skip) {
  QStringList files;
  const QDir base(QFileInfo(root).absoluteFilePath());
  QDirIterator it(base.path(), QDir::Files | QDir::NoDotAndDotDot, QDirIterator::Subdirectories);
  while (it.hasNext()) {
    const QString absolute = QFileInfo(it.next()).absoluteFilePath();
    if (!skip.isEmpty() && absolute.startsWith(skip + QLatin1Char('/'))) continue;
    files << base.relativeFilePath(absolute);
  }
  return files;
}

/// The pages of a figure that is on one side only, for the summary page.
std::vector<QByteArray> pagesOf(const QString& path, bool keepImages) {
  const reports::FigureFile file(path);
  std::vector<QByteArray> pages;
  for (int i = 0; i < file.pageCount(); ++i) {
    const QImage image = file.page(i);
    if (keepImages) pages.push_back(file.kind() == reports::FigureKind::png ? file.bytes() : reports::pngBytes(image));
  }
  return pages;
}

SummaryEntry::Status statusOf(const FigureComparison& c) {
  if (c.differs) return SummaryEntry::Status::differs;
  if (c.pixelsIdentical && (!c.data || c.data->verdict == reports::DataVerdict::identical)) return SummaryEntry::Status::identical;
  return SummaryEntry::Status::withinTolerance;
}

int rank(SummaryEntry::Status status) {
  switch (status) {
    case SummaryEntry::Status::differs: return 0;
    case SummaryEntry::Status::missingInNew: return 1;
    case SummaryEntry::Status::extraInNew: return 2;
    case SummaryEntry::Status::withinTolerance: return 3;
    case SummaryEntry::Status::identical: return 4;
  }
  return 5;
}

/// The diff image of a page: DIR/<path>-diff.png, or DIR/<path>-p<k>-diff.png in a PDF of
/// several pages.
QString diffImagePath(const QString& out, const QString& path, const FigureComparison& c, int page) {
  const bool paged = std::max(c.referencePages, c.newPages) > 1;
  return joined(out, paged ? QStringLiteral("%1-p%2-diff.png").arg(path).arg(page) : path + QStringLiteral("-diff.png"));
}


QJsonArray sizeJson(QSize size) { return QJsonArray{size.width(), size.height()}; }

QString changeName(reports::SeriesDifference::Change change) {
  switch (change) {
    case reports::SeriesDifference::Change::values: return QStringLiteral("values");
    case reports::SeriesDifference::Change::count: return QStringLiteral("count");
    case reports::SeriesDifference::Change::added: return QStringLiteral("added");
    case reports::SeriesDifference::Change::removed: return QStringLiteral("removed");
  }
  return QString();
}

QJsonObject dataJson(const reports::DataComparison& d) {
  QJsonArray differences;
  for (const reports::SeriesDifference& s : d.differences) {
    QJsonObject o{{QStringLiteral("name"), s.name},
                  {QStringLiteral("change"), changeName(s.change)},
                  {QStringLiteral("reference_count"), s.change == reports::SeriesDifference::Change::added ? QJsonValue() : QJsonValue(s.referenceCount)},
                  {QStringLiteral("new_count"), s.change == reports::SeriesDifference::Change::removed ? QJsonValue() : QJsonValue(s.newCount)}};
    if (s.change == reports::SeriesDifference::Change::values) {
      o[QStringLiteral("max_abs_difference")] = jsonNumber(s.maxAbsDifference);
      o[QStringLiteral("index")] = s.index;
      o[QStringLiteral("t")] = s.t ? QJsonValue(*s.t) : QJsonValue();
      o[QStringLiteral("reference_value")] = jsonNumber(s.referenceValue);
      o[QStringLiteral("new_value")] = jsonNumber(s.newValue);
      o[QStringLiteral("differing_values")] = s.differingValues;
    }
    differences.append(o);
  }
  QJsonArray notes;
  for (const reports::SidecarNote& n : d.notes)
    notes.append(QJsonObject{{QStringLiteral("field"), n.field}, {QStringLiteral("reference"), n.reference}, {QStringLiteral("new"), n.candidate}});
  return QJsonObject{{QStringLiteral("verdict"), reports::dataVerdictName(d.verdict)},
                     {QStringLiteral("data_tolerance"), d.dataTolerance},
                     {QStringLiteral("series_compared"), static_cast<qint64>(d.seriesCompared)},
                     {QStringLiteral("max_abs_difference"), jsonNumber(d.maxAbsDifference)},
                     {QStringLiteral("differences"), differences},
                     {QStringLiteral("notes"), notes}};
}

/// One figure to compare, or present on one side only.
struct Job {
  QString path;                   ///< relative path (directories) or the file name
  QString reference, candidate;   ///< the full paths
  bool inReference = true, inNew = true;
};

struct Outcome {
  bool directories = false;
  std::vector<SummaryEntry> entries;
  QStringList missing, extra, ignored;
};

SummaryEntry entryOf(const Job& job, const reports::CompareOptions& options) {
  SummaryEntry entry;
  entry.path = job.path;
  if (job.inReference && job.inNew) {
    entry.comparison = reports::compareFigureFiles(job.reference, job.candidate, options);
    entry.status = statusOf(*entry.comparison);
  } else {
    entry.status = job.inReference ? SummaryEntry::Status::missingInNew : SummaryEntry::Status::extraInNew;
    entry.onlySidePath = job.inReference ? job.reference : job.candidate;
    entry.onlySide = pagesOf(entry.onlySidePath, options.keepImages);
  }
  return entry;
}

/// The figures of two directories matched by relative path, with what is missing, extra and
/// ignored.
Outcome compareDirectories(const QString& reference, const QString& candidate, const reports::CompareOptions& options,
                           const QString& skip) {
  Outcome outcome;
  outcome.directories = true;
  const QStringList inReference = QFileInfo(reference).isDir() ? filesUnder(reference, skip) : QStringList();
  const QStringList inNew = filesUnder(candidate, skip);
  const std::set<QString> a(inReference.begin(), inReference.end()), b(inNew.begin(), inNew.end());
  QStringList all = inReference;
  for (const QString& path : inNew)
    if (!a.count(path)) all << path;
  naturalSort(all);
  std::set<QString> sidecars;
  for (const QString& path : all)
    if (isFigure(path)) sidecars.insert(reports::sidecarPath(path));
  std::vector<Job> jobs;
  for (const QString& path : all) {
    const bool inA = a.count(path) > 0, inB = b.count(path) > 0;
    const bool figure = isFigure(path);
    if (!figure && !sidecars.count(path)) {
      outcome.ignored << (inA && inB ? path : path + (inA ? QStringLiteral(" (REF only)") : QStringLiteral(" (NEW only)")));
      continue;
    }
    if (!inB) outcome.missing << path;
    if (!inA) outcome.extra << path;
    if (figure) jobs.push_back({path, joined(reference, path), joined(candidate, path), inA, inB});
  }
  for (const Job& job : jobs) outcome.entries.push_back(entryOf(job, options));
  return outcome;
}

void sortEntries(std::vector<SummaryEntry>& entries) {
  std::stable_sort(entries.begin(), entries.end(),
                   [](const SummaryEntry& x, const SummaryEntry& y) { return rank(x.status) < rank(y.status); });
}

bool anyDifference(const Outcome& outcome) {
  if (!outcome.missing.isEmpty() || !outcome.extra.isEmpty()) return true;
  return std::any_of(outcome.entries.begin(), outcome.entries.end(), [](const SummaryEntry& e) { return rank(e.status) <= 2; });
}

/// The diff images to write: path -> PNG bytes.
std::map<QString, QByteArray> diffImages(const Outcome& outcome, const QString& out) {
  std::map<QString, QByteArray> images;
  for (const SummaryEntry& e : outcome.entries) {
    if (!e.comparison) continue;
    for (const reports::PageComparison& page : e.comparison->pages)
      if (!page.diffPng.isEmpty()) images[diffImagePath(out, e.path, *e.comparison, page.page)] = page.diffPng;
  }
  return images;
}

QJsonObject entryJson(const SummaryEntry& e, const QString& out, bool written) {
  QJsonObject o{{QStringLiteral("path"), e.path}, {QStringLiteral("status"), statusName(e.status)}};
  if (!e.comparison) return o;
  const FigureComparison& c = *e.comparison;
  o[QStringLiteral("kind")] = c.kind == reports::FigureKind::png ? QStringLiteral("png") : QStringLiteral("pdf");
  o[QStringLiteral("reference")] = c.reference;
  o[QStringLiteral("new")] = c.candidate;
  o[QStringLiteral("problems")] = QJsonArray::fromStringList(c.problems);
  o[QStringLiteral("reference_pages")] = c.referencePages;
  o[QStringLiteral("new_pages")] = c.newPages;
  QJsonArray pages;
  for (const reports::PageComparison& page : c.pages) {
    const reports::PixelComparison& p = page.pixels;
    const QRect& r = p.changedRegion;
    pages.append(QJsonObject{
        {QStringLiteral("page"), page.page},
        {QStringLiteral("reference_size"), sizeJson(p.referenceSize)},
        {QStringLiteral("new_size"), sizeJson(p.newSize)},
        {QStringLiteral("rms"), p.sameSize ? QJsonValue(p.rms) : QJsonValue()},
        {QStringLiteral("max_difference"), p.sameSize ? QJsonValue(p.maxDifference) : QJsonValue()},
        {QStringLiteral("differing_pixels"), p.sameSize ? QJsonValue(p.differingPixels) : QJsonValue()},
        {QStringLiteral("differing_fraction"), p.sameSize ? QJsonValue(p.differingFraction) : QJsonValue()},
        {QStringLiteral("changed_region"), r.isEmpty() ? QJsonValue() : QJsonValue(QJsonArray{r.x(), r.y(), r.width(), r.height()})},
        {QStringLiteral("within_tolerance"), page.withinTolerance},
        {QStringLiteral("diff_image"), written && !page.diffPng.isEmpty() ? QJsonValue(diffImagePath(out, e.path, c, page.page)) : QJsonValue()}});
  }
  o[QStringLiteral("pages")] = pages;
  o[QStringLiteral("reference_sidecar")] = c.referenceSidecar.isEmpty() ? QJsonValue() : QJsonValue(c.referenceSidecar);
  o[QStringLiteral("new_sidecar")] = c.newSidecar.isEmpty() ? QJsonValue() : QJsonValue(c.newSidecar);
  o[QStringLiteral("data")] = c.data ? QJsonValue(dataJson(*c.data)) : QJsonValue();
  return o;
}

QString entryText(const SummaryEntry& e, const QString& out, bool written) {
  QString text = QStringLiteral("%1  %2\n").arg(statusName(e.status), -16).arg(e.path);
  if (!e.comparison) return text;
  const FigureComparison& c = *e.comparison;
  if (e.status == SummaryEntry::Status::identical) return text;
  for (const QString& line : reports::describeComparison(c)) text += QStringLiteral("    ") + line + QLatin1Char('\n');
  if (c.differs) text += QStringLiteral("    why it differs: %1\n").arg(c.problems.join(QStringLiteral("; ")));
  if (written)
    for (const reports::PageComparison& page : c.pages)
      if (!page.diffPng.isEmpty()) text += QStringLiteral("    diff image: %1\n").arg(diffImagePath(out, e.path, c, page.page));
  return text;
}

/// A copy of one new file over its reference.
struct Replacement {
  QString from, to;
};

QByteArray readAll(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) badInput(QStringLiteral("%1: cannot be read (%2)").arg(path, file.errorString()));
  return file.readAll();
}

/// The counts of a comparison in one line.
QString countsLine(const Outcome& outcome) {
  int differing = 0, identical = 0, within = 0;
  for (const SummaryEntry& e : outcome.entries) {
    differing += e.status == SummaryEntry::Status::differs;
    identical += e.status == SummaryEntry::Status::identical;
    within += e.status == SummaryEntry::Status::withinTolerance;
  }
  QStringList counts{QStringLiteral("%1 of %2 figure(s) differ").arg(differing).arg(outcome.entries.size())};
  if (!outcome.missing.isEmpty()) counts << QStringLiteral("%1 file(s) missing in NEW").arg(outcome.missing.size());
  if (!outcome.extra.isEmpty()) counts << QStringLiteral("%1 extra in NEW").arg(outcome.extra.size());
  counts << QStringLiteral("%1 within tolerance").arg(within) << QStringLiteral("%1 identical").arg(identical);
  if (!outcome.ignored.isEmpty()) counts << QStringLiteral("%1 file(s) ignored").arg(outcome.ignored.size());
  return counts.join(QStringLiteral(", ")) + QLatin1Char('\n');
}

/// --update: prints what it replaces, then copies each new figure that differs or is missing in
/// REF, with its sidecar, over the reference. Deletes nothing.
int updateReferences(const Outcome& outcome, const QString& reference, const QString& candidate, bool json, QJsonObject document,
                     QString text) {
  std::vector<Replacement> copies;
  std::set<QString> scheduled;
  QJsonArray replaced, kept;
  text += countsLine(outcome);
  for (const SummaryEntry& e : outcome.entries) {
    const QString to = outcome.directories ? joined(reference, e.path) : reference;
    const QString from = outcome.directories ? joined(candidate, e.path) : candidate;
    if (e.status == SummaryEntry::Status::missingInNew) {
      text += QStringLiteral("keeping %1: missing in NEW (not deleted)\n").arg(to);
      kept.append(to);
      continue;
    }
    if (e.status != SummaryEntry::Status::differs && e.status != SummaryEntry::Status::extraInNew) continue;
    text += e.comparison ? QStringLiteral("replacing %1 by %2 (%3)\n").arg(to, from, e.comparison->problems.join(QStringLiteral("; ")))
                         : QStringLiteral("adding %1 from %2 (missing in REF)\n").arg(to, from);
    copies.push_back({from, to});
    QJsonObject r{{QStringLiteral("reference"), to}, {QStringLiteral("new"), from}};
    const QString fromSidecar = reports::sidecarPath(from), toSidecar = reports::sidecarPath(to);
    // A PNG and a PDF of one stem share their sidecar: it is copied once.
    if (QFileInfo(fromSidecar).isFile() && scheduled.insert(toSidecar).second &&
        (!QFileInfo(toSidecar).isFile() || readAll(fromSidecar) != readAll(toSidecar))) {
      text += QStringLiteral("  and its sidecar %1 by %2\n").arg(toSidecar, fromSidecar);
      copies.push_back({fromSidecar, toSidecar});
      r[QStringLiteral("sidecar")] = toSidecar;
    }
    replaced.append(r);
  }
  if (copies.empty()) text += QStringLiteral("nothing to replace: the references match\n");
  // What is replaced is printed before it is.
  if (!json) writeOut(text);
  for (const Replacement& copy : copies) {
    const QString folder = QFileInfo(copy.to).absolutePath();
    if (!QDir().mkpath(folder)) badInput(QStringLiteral("%1: cannot create the folder").arg(folder));
    writeFileAtomically(copy.to, readAll(copy.from));
  }
  if (json) {
    QJsonArray figures;
    for (const SummaryEntry& e : outcome.entries) figures.append(entryJson(e, QString(), false));
    document[QStringLiteral("figures")] = figures;
    document[QStringLiteral("replaced")] = replaced;
    document[QStringLiteral("kept")] = kept;
    writeJson(document);
  } else if (!copies.empty()) {
    writeOut(QStringLiteral("replaced %1 file(s) in %2\n").arg(copies.size()).arg(reference));
  }
  return kSuccess;
}

/// Writes the diff images and then the summary page into `out` (the page last: it exists only
/// when everything it shows does), and prints the verdicts.
int writeComparison(const Outcome& outcome, const QString& out, const reports::CompareOptions& options, bool json,
                    QJsonObject document, QString text) {
  if (!QDir().mkpath(out) || !QFileInfo(out).isDir()) badInput(QStringLiteral("--out: cannot create the folder %1").arg(out));
  for (const auto& [path, bytes] : diffImages(outcome, out)) {
    const QString folder = QFileInfo(path).absolutePath();
    if (!QDir().mkpath(folder)) badInput(QStringLiteral("%1: cannot create the folder").arg(folder));
    writeFileAtomically(path, bytes);
  }
  reports::ComparisonSummary summary;
  summary.reference = document[QStringLiteral("reference")].toString();
  summary.candidate = document[QStringLiteral("new")].toString();
  summary.tolerance = options.tolerance;
  summary.dataTolerance = options.dataTolerance;
  summary.entries = outcome.entries;
  summary.missingFiles = outcome.missing;
  summary.extraFiles = outcome.extra;
  summary.ignoredFiles = outcome.ignored;
  const QString index = joined(out, QStringLiteral("index.html"));
  writeFileAtomically(index, reports::summaryHtml(summary));

  if (json) {
    QJsonArray figures;
    for (const SummaryEntry& e : outcome.entries) figures.append(entryJson(e, out, true));
    document[QStringLiteral("figures")] = figures;
    document[QStringLiteral("summary")] = index;
    writeJson(document);
  } else {
    for (const SummaryEntry& e : outcome.entries) text += entryText(e, out, true);
    // The figures missing or extra are listed above; their sidecars (and sidecars alone) here.
    const auto sidecarsOf = [](const QStringList& files) {
      QStringList sidecars;
      for (const QString& f : files)
        if (!isFigure(f)) sidecars << f;
      return sidecars;
    };
    if (const QStringList m = sidecarsOf(outcome.missing); !m.isEmpty())
      text += QStringLiteral("sidecars missing in NEW: %1\n").arg(m.join(QStringLiteral(", ")));
    if (const QStringList e = sidecarsOf(outcome.extra); !e.isEmpty())
      text += QStringLiteral("sidecars extra in NEW: %1\n").arg(e.join(QStringLiteral(", ")));
    if (!outcome.ignored.isEmpty()) text += QStringLiteral("ignored: %1\n").arg(outcome.ignored.join(QStringLiteral(", ")));
    text += countsLine(outcome);
    text += QStringLiteral("summary page: %1\n").arg(index);
    writeOut(text);
  }
  return anyDifference(outcome) ? kDifferences : kSuccess;
}

}  // namespace

int compareCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("tolerance"), QStringLiteral("RMS tolerance"), QStringLiteral("RMS")});
  parser.addOption({QStringLiteral("data-tolerance"), QStringLiteral("data tolerance"), QStringLiteral("ABS")});
  parser.addOption({QStringLiteral("out"), QStringLiteral("the summary folder"), QStringLiteral("DIR")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("machine-readable output")});
  parser.addOption({QStringLiteral("update"), QStringLiteral("replace the references that differ")});
  parser.addOption({{QStringLiteral("h"), QStringLiteral("help")}, QStringLiteral("help")});
  parseOrThrow(parser, arguments);
  if (parser.isSet(QStringLiteral("help"))) {
    writeOut(kCompareUsage.arg(shortest(reports::kDefaultTolerance)));
    return kSuccess;
  }
  reports::CompareOptions options;
  options.tolerance = nonNegativeOption(parser, QStringLiteral("tolerance"), reports::kDefaultTolerance,
                                        QStringLiteral("an RMS on 0-255 pixel values"));
  options.dataTolerance = nonNegativeOption(parser, QStringLiteral("data-tolerance"), 0.0,
                                            QStringLiteral("the largest |a - b| allowed in the sidecars' series"));
  const bool update = parser.isSet(QStringLiteral("update"));
  const bool json = parser.isSet(QStringLiteral("json"));
  if (update && parser.isSet(QStringLiteral("out")))
    throw UsageError{QStringLiteral("--out: no summary is written with --update")};
  const QString out = parser.isSet(QStringLiteral("out")) ? parser.value(QStringLiteral("out")) : QStringLiteral("koopinv-compare");
  if (out.isEmpty()) throw UsageError{QStringLiteral("--out: expected a folder, got ''")};
  const QStringList positional = parser.positionalArguments();
  if (positional.size() != 2)
    throw UsageError{QStringLiteral("compare: expected REF and NEW (two PNG files, two PDF files or two directories), got %1 argument(s)")
                         .arg(positional.size())};
  const QString& reference = positional[0];
  const QString& candidate = positional[1];
  const auto absolute = [](const QString& path) { return QDir::cleanPath(QFileInfo(path).absoluteFilePath()); };
  const QString outAbsolute = absolute(out);
  if (!update && (outAbsolute == absolute(reference) || outAbsolute == absolute(candidate)))
    throw UsageError{QStringLiteral("--out: expected a folder other than REF and NEW, got '%1'").arg(out)};
  options.keepImages = !update;

  // What REF and NEW are. With --update a reference that does not exist yet is created.
  const InputKind newKind = inputKind(candidate);
  const bool referenceExists = QFileInfo::exists(reference);
  const InputKind referenceKind = !referenceExists && update ? newKind : inputKind(reference);
  if (referenceKind != newKind)
    badInput(QStringLiteral("compare: expected two PNG files, two PDF files or two directories, got %1 and %2")
                 .arg(kindPhrase(referenceKind, reference), kindPhrase(newKind, candidate)));

  // Everything is read and checked before anything is written.
  Outcome outcome;
  const QString skip = update ? QString() : outAbsolute;
  try {
    if (newKind == InputKind::directory) {
      outcome = compareDirectories(reference, candidate, options, skip);
    } else {
      const QString name = QFileInfo(candidate).fileName();
      outcome.entries.push_back(entryOf({name, reference, candidate, referenceExists, true}, options));
      if (!referenceExists) outcome.extra << name;
    }
  } catch (const reports::FigureFileError& error) {
    badInput(QString::fromUtf8(error.what()));
  }
  sortEntries(outcome.entries);
  const bool differs = anyDifference(outcome);

  QJsonObject document{{QStringLiteral("reference"), reference},
                       {QStringLiteral("new"), candidate},
                       {QStringLiteral("tolerance"), options.tolerance},
                       {QStringLiteral("data_tolerance"), options.dataTolerance},
                       {QStringLiteral("differs"), differs},
                       {QStringLiteral("missing"), QJsonArray::fromStringList(outcome.missing)},
                       {QStringLiteral("extra"), QJsonArray::fromStringList(outcome.extra)},
                       {QStringLiteral("ignored"), QJsonArray::fromStringList(outcome.ignored)}};
  QString text = QStringLiteral("comparing %1 (new) with %2 (reference): RMS tolerance %3, data tolerance %4\n")
                     .arg(candidate, reference, shortest(options.tolerance), shortest(options.dataTolerance));
  if (update) return updateReferences(outcome, reference, candidate, json, document, text);
  return writeComparison(outcome, out, options, json, document, text);
}

}  // namespace koopinv::app
