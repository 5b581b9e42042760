// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/compare_command.h"

#include <cmath>

#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>

#include "app/cli/command_line.h"
#include "app/cli/exit_codes.h"
#include "app/report/render_module_loader.h"
#include "common/shortest_text.h"
#include "reports/compare/default_tolerance.h"

namespace koopinv::app {
namespace {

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

double nonNegativeOption(const QCommandLineParser& parser, const QString& name, double fallback, const QString& what) {
  if (!parser.isSet(name)) return fallback;
  const QString text = parser.value(name);
  bool ok = false;
  const double value = text.toDouble(&ok);
  if (!ok || !std::isfinite(value) || value < 0)
    throw UsageError{QStringLiteral("--%1: expected a non-negative number (%2), got '%3'").arg(name, what, text)};
  return value;
}

}  // namespace

int compareCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("tolerance"), QStringLiteral("RMS tolerance"), QStringLiteral("RMS")});
  parser.addOption({QStringLiteral("data-tolerance"), QStringLiteral("data tolerance"), QStringLiteral("ABS")});
  parser.addOption({QStringLiteral("out"), QStringLiteral("the summary folder"), QStringLiteral("DIR")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("machine-readable output")});
  parser.addOption({QStringLiteral("update"), QStringLiteral("replace the references that differ")});
  if (parseOrHelp(parser, arguments, kCompareUsage.arg(shortestText(reports::kDefaultTolerance)))) return kSuccess;
  reports::CompareRequest request;
  request.tolerance = nonNegativeOption(parser, QStringLiteral("tolerance"), reports::kDefaultTolerance,
                                        QStringLiteral("an RMS on 0-255 pixel values"));
  request.dataTolerance = nonNegativeOption(parser, QStringLiteral("data-tolerance"), 0.0,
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
  request.update = update;
  request.json = json;
  request.reference = reference;
  request.candidate = candidate;
  request.out = out;
  request.outAbsolute = outAbsolute;
  const reports::ComparePrinter print{[](const QString& text) { writeOut(text); },
                                      [](const QJsonObject& object) { writeJson(object); }};
  return renderModule().compare(request, print) ? kDifferences : kSuccess;
}

}  // namespace koopinv::app
