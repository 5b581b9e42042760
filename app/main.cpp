// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QHashFunctions>

#include <malloc.h>
#include <sys/mman.h>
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
  if (command != "run" && command != "report" && command != "plot") return false;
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

/// koopinv allocates and frees blocks of megabytes, again and again: the basis of a case (2N + r
/// rows over every grid point), the outputs of its experiments, page bitmaps and figure images.
/// glibc maps each block above its mmap threshold afresh and unmaps it when it is freed, and
/// grows and trims its heaps a little at a time, so the next block is faulted in 4 KiB page by
/// page again: perf showed the page faults of fresh buffers as a third of `koopinv run paper
/// --no-store --no-report` and 10-15% of `koopinv compare` (about 1,000 mprotect and brk calls).
/// So: blocks up to 32 MB (the largest mmap threshold mallopt takes on 64-bit) come from the
/// heap, the heap grows by 64 MB at a time, freed memory is kept for the next block rather than
/// trimmed; and the main heap's first 96 MB are asked for as transparent huge pages (faulted in
/// 2 MiB at a time where the kernel allows it, /sys/kernel/mm/transparent_hugepage). Untouched
/// pages are not resident; the peak is what is in use at once. (One heap for all threads, so
/// that theirs would be huge pages too, made noise-sweep 12% slower.) docs/performance.md has
/// the times.
void keepFreedMemory() {
  constexpr int kHeapBlock = 32 << 20;
  constexpr std::uintptr_t kHugePage = 2 << 20;
  mallopt(M_MMAP_THRESHOLD, kHeapBlock);
  mallopt(M_TRIM_THRESHOLD, 8 * kHeapBlock);
  mallopt(M_TOP_PAD, 2 * kHeapBlock);
  // Grow the heap now, by a block below the mmap threshold and M_TOP_PAD (about 96 MB, not
  // touched), and advise it while no page of it is resident.
  void* volatile block = std::malloc(kHeapBlock - (1 << 20));
  std::free(block);
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const auto heap = static_cast<std::uintptr_t>(mallinfo2().arena);
  if (end == static_cast<std::uintptr_t>(-1) || heap == 0 || heap > end) return;
  const std::uintptr_t first = (end - heap + kHugePage - 1) & ~(kHugePage - 1), last = end & ~(kHugePage - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

}  // namespace

int main(int argc, char** argv) {
  keepFreedMemory();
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
