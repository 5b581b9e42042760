// SPDX-License-Identifier: GPL-3.0-or-later
// The numbers of the built-in studies pinned bit for bit: for every case of paper-nominal,
// paper-disturbed, paper-monte-carlo, generalization and a subset of paper-sweep, computed as
// `koopinv run` computes them (the study file through app/study, runCase at the study's seed),
// an FNV-1a hash of K, the singular values, the rank, threshold and residual, the tracking
// metrics and the tracking series (their float64 bytes, in a fixed order), compared with the
// hash the code gave when these constants were written (commit 8d6ebb7).
//
// Why the bits must not change: a stored run is named by (study, seed, code version) and
// `koopinv run --resume`, `runs diff` and the shard merge compare stored numbers with newly
// computed ones; the golden figures and the paper's numbers were recorded from these bytes. A
// faster simulation step (wider vectors, variates drawn a block at a time) must compute the same
// sums in the same order, so it must give these bytes on every x86-64 machine, with any thread
// count and block size. A change that is meant to change the numbers (a new method, a changed
// stream) changes these constants in the same commit, with the reason; anything else that moves
// a bit here is a bug.
//
// The metrics hashed are the five of commit 8d6ebb7 (max_abs_error .. sample_max_abs_error), by
// name, so the pins stay those constants; the input's metrics added since (max_abs_u,
// max_abs_du_dt) are computed from u and t, which the hash pins: every entry's are checked against
// their definition over those pinned series, bit for bit.
//
// paper-sweep has 260 cases (about 2 s); the test pins 9 of them, the corners of the (N, dt)
// grid and the cases whose series the study stores, so that it runs in about a second.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/study/study_file.h"
#include "core/study.h"
#include "core/work_pool.h"

namespace koopinv::app {
namespace {

/// FNV-1a, 64 bits, over bytes fed in order.
class Fnv1a {
 public:
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      hash_ ^= p[i];
      hash_ *= 0x100000001B3ULL;
    }
  }
  void number(double value) { bytes(&value, sizeof value); }
  void integer(std::int64_t value) { bytes(&value, sizeof value); }
  /// The size, then the float64 bytes in Eigen's (column-major) order.
  void matrix(const Eigen::Ref<const Eigen::MatrixXd>& m) {
    integer(m.rows());
    integer(m.cols());
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) number(m(i, j));
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xCBF29CE484222325ULL;
};

/// The metrics the pins were computed with, in their order then.
constexpr const char* kPinnedMetrics[] = {"max_abs_error", "rms_error", "clean_max_abs_error", "clean_rms_error", "sample_max_abs_error"};

/// The hash of one entry of a case: its label, status, fit and tracking, in this order.
std::uint64_t entryHash(const CaseResult& r) {
  Fnv1a h;
  h.bytes(r.label.data(), r.label.size());
  h.integer(static_cast<std::int64_t>(r.status));
  h.matrix(r.fit.K);
  h.matrix(r.fit.singularValues);
  h.integer(r.fit.rank);
  h.number(r.fit.threshold);
  h.number(r.fit.residual);
  h.number(r.fit.lambda);
  h.integer(r.tracking.metrics.has_value() ? 1 : 0);
  if (r.tracking.metrics)
    for (const char* name : kPinnedMetrics)
      for (const MetricField& metric : kTrackingMetrics)
        if (std::strcmp(metric.name, name) == 0) h.number(*r.tracking.metrics.*metric.value);
  for (const SeriesField& series : kTrackingSeries) h.matrix(r.tracking.*series.values);
  h.integer(r.tracking.diverged ? 1 : 0);
  h.number(r.tracking.divergedAt);
  return h.value();
}

std::string hex(std::uint64_t value) {
  std::ostringstream text;
  text << "0x" << std::hex << std::uppercase << std::setw(16) << std::setfill('0') << value << "ULL";
  return text.str();
}

/// max_abs_u and max_abs_du_dt of an entry, against their definition (core/tracking.h) over its
/// pinned u and t, bit for bit.
void expectInputMetrics(const CaseResult& r, const char* study) {
  if (!r.tracking.metrics) return;
  const Eigen::RowVectorXd& u = r.tracking.u;
  const Eigen::RowVectorXd& t = r.tracking.t;
  ASSERT_GT(u.size(), 1) << study << ", \"" << r.label << "\"";
  double slope = 0.0;
  for (Eigen::Index k = 0; k + 1 < u.size(); ++k) slope = std::max(slope, std::abs(u(k + 1) - u(k)) / (t(k + 1) - t(k)));
  EXPECT_EQ(r.tracking.metrics->maxAbsU, u.cwiseAbs().maxCoeff()) << study << ", \"" << r.label << "\"";
  EXPECT_EQ(r.tracking.metrics->maxAbsDuDt, slope) << study << ", \"" << r.label << "\"";
}

using Pins = std::map<std::string, std::uint64_t>;  // entry label -> hash

/// Runs the cases of `study` whose label `pins` names (all of them when `allCases`) and compares
/// every entry's hash with its pin. On a mismatch it prints the computed table, so a deliberate
/// change of the numbers can replace it whole.
void expectPinned(const char* study, const Pins& pins, bool allCases, const CaseOptions& options = {}) {
  const LoadedStudy loaded = loadStudy(QString::fromLatin1(study));
  std::ostringstream computed;
  std::size_t checked = 0;
  for (const CaseSpec& spec : loaded.study.cases) {
    if (!allCases && pins.count(spec.label) == 0) continue;
    for (const CaseResult& entry : runCase(spec, loaded.study.seed, options)) {
      const std::uint64_t hash = entryHash(entry);
      computed << "      {\"" << entry.label << "\", " << hex(hash) << "},\n";
      const auto pin = pins.find(entry.label);
      if (pin == pins.end()) {
        ADD_FAILURE() << study << ": no pin for \"" << entry.label << "\"";
        continue;
      }
      ++checked;
      EXPECT_EQ(hex(hash), hex(pin->second)) << study << ", \"" << entry.label << "\"";
      expectInputMetrics(entry, study);
    }
  }
  EXPECT_EQ(checked, pins.size()) << study << ": some pins name no entry";
  if (::testing::Test::HasFailure()) ADD_FAILURE() << study << " computed:\n" << computed.str();
}

TEST(PinnedNumbers, PaperNominal) {
  expectPinned("paper-nominal", {
      {"default", 0x6C968F0E735B5CDAULL},
  }, true);
}

TEST(PinnedNumbers, PaperDisturbed) {
  expectPinned("paper-disturbed", {
      {"default", 0xCFB233279131C0C2ULL},
  }, true);
}

TEST(PinnedNumbers, PaperMonteCarlo) {
  expectPinned("paper-monte-carlo", {
      {"M=1", 0x846425BC3D10A115ULL},
      {"M=5", 0x0C1A065B28E7F1C9ULL},
      {"M=10", 0x27DE59559965D608ULL},
  }, true);
}

// The same bytes on two threads, in blocks of 16 experiments (the default is one block of 48).
TEST(PinnedNumbers, PaperMonteCarloOnTwoThreadsInBlocks) {
  WorkPool pool(2);
  CaseOptions options;
  options.pool = &pool;
  options.blockRows = 16;
  expectPinned("paper-monte-carlo", {
      {"M=1", 0x846425BC3D10A115ULL},
      {"M=5", 0x0C1A065B28E7F1C9ULL},
      {"M=10", 0x27DE59559965D608ULL},
  }, true, options);
}

TEST(PinnedNumbers, PaperSweepCornersAndStoredCases) {
  expectPinned("paper-sweep", {
      {"N=2 dt=0.05", 0x08F49A07A74E9503ULL},
      {"N=2 dt=1", 0xE5574C05FFF451EEULL},
      {"N=6 dt=1", 0xDCC387C3568A1276ULL},
      {"N=10 dt=0.5", 0x5E9538B88A65F5E8ULL},
      {"N=20 dt=0.05", 0x9E2AE6E401D5E0D5ULL},
      {"N=20 dt=0.5", 0x59C36C72213A3149ULL},
      {"N=40 dt=0.25", 0x627FC2162A37514BULL},
      {"N=60 dt=0.05", 0xB88AACA1868E7B98ULL},
      {"N=60 dt=1", 0x788B165E867C79A7ULL},
  }, false);
}

TEST(PinnedNumbers, Generalization) {
  expectPinned("generalization", {
      {"sine-trained (paper) / smooth step", 0xC7EFD5309E087E80ULL},
      {"sine-trained (paper) / fast step", 0x297DB4ECE60B62F2ULL},
      {"sine-trained (paper) / multisine", 0x59E4FF2E619083B3ULL},
      {"multisine per-basis / smooth step", 0x2ED897BD94D7F554ULL},
      {"multisine per-basis / fast step", 0xE9C2AC9840F1C188ULL},
      {"multisine per-basis / multisine", 0xCB1B16E9A62D411BULL},
      {"multisine shifted / smooth step", 0x506544E85ECC46CFULL},
      {"multisine shifted / fast step", 0xE8AE7A15D5E660FEULL},
      {"multisine shifted / multisine", 0xBACEC86E5677E095ULL},
      {"multisine 5% noise / smooth step", 0xCD7CB4FFA17DD1BCULL},
      {"multisine 5% noise / fast step", 0x2A4DCB9AFF967FE6ULL},
      {"multisine 5% noise / multisine", 0xADE4D9826B5A7C1AULL},
      {"ridge gcv 5% noise / smooth step", 0xCB46C4D5EB5E702FULL},
      {"ridge gcv 5% noise / fast step", 0xA618BD4BD4F52222ULL},
      {"ridge gcv 5% noise / multisine", 0xBBC145E698098EF3ULL},
      {"ridge holdout 5% noise / smooth step", 0x218B7B79782705E9ULL},
      {"ridge holdout 5% noise / fast step", 0x052913C0D9666522ULL},
      {"ridge holdout 5% noise / multisine", 0xD127D967800FF7B2ULL},
      {"shifted 5% noise / smooth step", 0xC90FFAF0670F3AF0ULL},
      {"shifted 5% noise / fast step", 0xEA51AB12489E2897ULL},
      {"shifted 5% noise / multisine", 0x10D594CF5F0F1900ULL},
      {"stable inverse / smooth step", 0x97703B6E65DA125EULL},
      {"stable inverse / fast step", 0xD4E786D4AF17B22FULL},
      {"stable inverse / multisine", 0x2BFC180B0320744FULL},
      {"causal inverse / smooth step", 0x7FAB6297863D20F5ULL},
      {"causal inverse / fast step", 0xA086F1246B84BE3CULL},
      {"causal inverse / multisine", 0xC2D378F03CFB7242ULL},
  }, true);
}

}  // namespace
}  // namespace koopinv::app
