// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QHashFunctions>

#include <unistd.h>

#include "app/cli/cli.h"
#include "app/cli/exit_codes.h"
#include "app/report/render_module_loader.h"
#include "common/errors.h"

namespace {

/// Whether the command draws (and so needs the drawing module's QApplication: QCustomPlot is a
/// QWidget). `run`
/// draws its report unless told not to, or when it only checks, stores a shard's parts or
/// prints its help; `report` draws unless it prints its help.
bool draws(int argc, char** argv) {
  if (argc < 2) return false;
  const QByteArray command(argv[1]);
  if (command != "run" && command != "report") return false;
  for (int i = 2; i < argc; ++i) {
    const QByteArray option(argv[i]);
    if (option == "-h" || option == "--help") return false;
    if (command == "run" && (option == "--no-report" || option == "--no-store" || option == "--check" ||
                             option == "--shard" || option.startsWith("--shard=")))
      return false;
  }
  return true;
}

/// Headless by default, and deterministic: offscreen unless the user chose a platform, a
/// fixed hash seed and UTC (both change the bytes of Qt's PDFs otherwise).
void prepareEnvironment() {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  if (qEnvironmentVariableIsEmpty("XDG_RUNTIME_DIR")) {
    const QString dir = QDir::temp().filePath(QStringLiteral("koopinv-runtime-%1").arg(QString::number(getuid())));
    QDir().mkpath(dir);
    QFile::setPermissions(dir, QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
    qputenv("XDG_RUNTIME_DIR", dir.toLocal8Bit());
  }
  qputenv("TZ", "UTC");
  tzset();
  QHashSeed::setDeterministicGlobalSeed();
}

}  // namespace

int main(int argc, char** argv) {
  prepareEnvironment();
  // The commands that draw nothing start with Qt Core alone; the others load the drawing
  // module first (app/report/render_module_loader.h), which makes their QApplication.
  std::unique_ptr<QCoreApplication> application;
  if (draws(argc, argv)) {
    try {
      application.reset(koopinv::app::renderModule().createApplication(argc, argv));
    } catch (const koopinv::InputError& error) {
      std::fprintf(stderr, "koopinv: error: %s\n", error.what());
      return koopinv::app::kInvalidInput;
    }
  } else {
    application = std::make_unique<QCoreApplication>(argc, argv);
  }
  QCoreApplication::setApplicationName(QStringLiteral("koopinv"));
  return koopinv::app::runCli(QCoreApplication::arguments());
}
