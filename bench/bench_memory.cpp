// SPDX-License-Identifier: GPL-3.0-or-later
// The memory of one case against its estimate (core/cost.h): computes one case of a built-in study
// with its sizes overridden, on a pool of --threads threads, and prints the estimate next to the
// process's peak resident set (getrusage ru_maxrss) before and after. A measurement, not a timed
// test: each case needs its own process, as ru_maxrss is the peak of the process's lifetime
// (bench/memory.sh runs a set).
//
//   koopinv-bench-memory [--study S] [--N n] [--samples FIRST,STEP,COUNT] [--horizon T]
//                        [--repetitions M] [--noise A] [--design per-basis|shifted] [--threads k]
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "app/study/builtin_studies.h"
#include "app/study/study_file.h"
#include "core/cost.h"
#include "core/study.h"
#include "core/work_pool.h"

namespace {

using namespace koopinv;

double peakMegabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // kilobytes on Linux
}

double megabytes(std::int64_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

[[noreturn]] void usage(const char* message) {
  std::fprintf(stderr, "koopinv-bench-memory: %s\n", message);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::string study = "paper-nominal";
  int threads = 1;
  CaseSpec spec;
  bool loaded = false;
  const auto load = [&] {
    if (!loaded) spec = app::loadStudy(QString::fromStdString(study)).study.cases.front();
    loaded = true;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string option = argv[i];
    if (i + 1 >= argc) usage("every option takes a value");
    const char* value = argv[++i];
    if (option == "--study") {
      if (loaded) usage("--study must come first");
      study = value;
      continue;
    }
    load();
    if (option == "--N") {
      spec.op.N = std::atoi(value);
    } else if (option == "--samples") {
      double first = 0, step = 0;
      int count = 0;
      if (std::sscanf(value, "%lf,%lf,%d", &first, &step, &count) != 3) usage("--samples FIRST,STEP,COUNT");
      spec.identification.samples = SampleSpec{first, step, count};
    } else if (option == "--horizon") {
      spec.tracking.horizon = std::atof(value);
      spec.tracking.windowEnd = spec.tracking.horizon;
    } else if (option == "--repetitions") {
      spec.identification.repetitions = std::atoi(value);
    } else if (option == "--noise") {
      const double a = std::atof(value);
      spec.identification.disturbance = Disturbance{a, a, 0.01};
    } else if (option == "--design") {
      spec.identification.design = std::strcmp(value, "shifted") == 0 ? Design::shifted : Design::per_basis;
      if (spec.identification.design == Design::shifted) spec.identification.settle = 0.0;
    } else if (option == "--threads") {
      threads = std::atoi(value);
    } else {
      usage(("unknown option " + option).c_str());
    }
  }
  load();
  const std::vector<std::string> problems = gridProblems(spec);
  if (!problems.empty()) usage(problems.front().c_str());

  const CaseCost cost = estimateCaseCost(spec, threads);
  const double before = peakMegabytes();
  const auto start = std::chrono::steady_clock::now();
  double K0 = 0.0;
  {
    WorkPool pool(threads);
    const std::vector<CaseResult> entries = runCase(spec, 1, &pool);
    K0 = entries.front().fit.K.size() > 0 ? entries.front().fit.K(0) : 0.0;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("case            %s: N = %d, J = %d, horizon = %g, M = %d, %s, %d threads\n", study.c_str(), spec.op.N,
                spec.identification.samples.count, spec.tracking.horizon, spec.identification.repetitions,
                designName(spec.identification.design), threads);
    std::printf("experiments     %lld (%lld grid points simulated), %.2f s, K(0) = %.17g\n",
                static_cast<long long>(cost.experiments), static_cast<long long>(cost.experimentSteps), seconds, K0);
    std::printf("estimate        working %.1f MB + results %.1f MB = %.1f MB (stored %.1f MB); %s: %s\n",
                megabytes(cost.workingBytes), megabytes(cost.resultBytes),
                megabytes(cost.workingBytes + cost.resultBytes), megabytes(cost.storedBytes), cost.field.c_str(),
                cost.driver.c_str());
    const double after = peakMegabytes();
    std::printf("max RSS         %.1f MB before the case, %.1f MB after: %.1f MB for the case, %.2f x the estimate\n",
                before, after, after - before,
                (after - before) / std::max(1e-9, megabytes(cost.workingBytes + cost.resultBytes)));
  }
  return 0;
}
