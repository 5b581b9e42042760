// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include <unsupported/Eigen/MatrixFunctions>

#include "core/random_stream.h"

// The wider step loops (AVX2, AVX-512) are compiled from the same source with GCC's target
// attributes and chosen at run time; other compilers and processors use the baseline one.
#if defined(__x86_64__) && defined(__GNUC__)
#define KOOPINV_X86_PATHS 1
#else
#define KOOPINV_X86_PATHS 0
#endif

namespace koopinv {

const char* holdName(Hold hold) {
  switch (hold) {
    case Hold::foh: return "foh";
    case Hold::zoh: return "zoh";
    case Hold::partition: return "partition";
  }
  return "unknown";
}

Eigen::Index wholeSteps(double span, double step) {
  if (!(step > 0.0) || !std::isfinite(span) || span < 0.0) return -1;
  const double q = span / step;
  const double n = std::round(q);
  if (std::abs(q - n) > 1e-9 * std::max(1.0, std::abs(q))) return -1;
  return static_cast<Eigen::Index>(n);
}

Discretisation discretise(const Plant& plant, double step, Hold hold) {
  if (!(step > 0.0)) throw std::invalid_argument("discretise: expected a positive step");
  const Eigen::Index n = plant.order();
  // The augmented matrix of the header: states x, u, v (the slope of u over the step), w.
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 3, n + 3);
  M.topLeftCorner(n, n) = plant.A * step;
  M.block(0, n, n, 1) = plant.B * step;
  M.block(0, n + 2, n, 1) = plant.G * step;
  M(n, n + 1) = 1.0;
  const Eigen::MatrixXd E = M.exp();

  Discretisation d;
  d.hold = hold;
  d.step = step;
  d.Phi = E.topLeftCorner(n, n);
  const Eigen::VectorXd Gz = E.block(0, n, n, 1);      // int_0^h e^(A s) ds B
  const Eigen::VectorXd Gr = E.block(0, n + 1, n, 1);  // int_0^h e^(A (h-s)) (s/h) ds B
  const Eigen::VectorXd Gw = E.block(0, n + 2, n, 1);  // int_0^h e^(A s) ds G
  switch (hold) {
    case Hold::foh:
      d.inputNow = Gz - Gr;
      d.inputNext = Gr;
      d.disturbance = Gw;
      break;
    case Hold::zoh:
      d.inputNow = Gz;
      d.inputNext = Eigen::VectorXd::Zero(n);
      d.disturbance = Gw;
      break;
    case Hold::partition:  // Eq. (34) as a left Riemann sum: e^(A h) (x_k + h (B u_k + G w_k))
      d.inputNow = d.Phi * plant.B * step;
      d.inputNext = Eigen::VectorXd::Zero(n);
      d.disturbance = d.Phi * plant.G * step;
      break;
  }
  return d;
}

const char* instructionSetName(InstructionSet set) {
  switch (set) {
    case InstructionSet::sse2: return "sse2";
    case InstructionSet::avx2: return "avx2";
    case InstructionSet::avx512: return "avx512";
  }
  return "unknown";
}

std::vector<InstructionSet> supportedInstructionSets() {
  std::vector<InstructionSet> sets{InstructionSet::sse2};
#if KOOPINV_X86_PATHS
  __builtin_cpu_init();  // checks the processor and that the operating system saves the registers
  if (__builtin_cpu_supports("avx2")) sets.push_back(InstructionSet::avx2);
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")) sets.push_back(InstructionSet::avx512);
#endif
  return sets;
}

namespace {

/// What the step loop reads and writes; simulateBatch owns every buffer. The state is stored one
/// column per component, X(j, l) at l m + j (the m experiments of a component contiguous), in
/// two buffers: a step reads `cur` and writes `next`, so a block of experiments may be advanced
/// twice in one step (the overlapping last block) with the same result.
struct StepLoop {
  Eigen::Index n = 0, m = 0;
  const double* phi = nullptr;    ///< Phi, n x n, row by row: Phi(i, l) at i n + l
  const double* drive = nullptr;  ///< d, n
  const double* gw = nullptr;     ///< Gw, n
  double aw = 0.0;                ///< a_w
  const double* U = nullptr;      ///< u_k of experiment j at k m + j
  double* cur = nullptr;          ///< xi_k
  double* next = nullptr;         ///< xi_(k+1)
  // The process variates (a_w != 0 only), drawn as the loop steps: a variate is a function of
  // its key and draw, so a held draw is drawn again rather than stored.
  const std::uint64_t* keys = nullptr;  ///< m stream keys
  Eigen::Index holdSteps = 1;
};

/// V doubles in one vector register, as GCC's vector extension (V = 1: a plain double), and the
/// integers of the same width. Arithmetic on them is lane by lane, the IEEE operations of the
/// scalar code.
template <int V>
struct Lanes {
  typedef double D __attribute__((vector_size(8 * V)));
  typedef std::uint64_t I __attribute__((vector_size(8 * V)));
};
template <>
struct Lanes<1> {
  using D = double;
  using I = std::uint64_t;
};

template <class T>
[[gnu::always_inline]] inline void load(T& v, const double* p) { std::memcpy(&v, p, sizeof v); }
template <class T>
[[gnu::always_inline]] inline void store(double* p, const T& v) { std::memcpy(p, &v, sizeof v); }

/// |v| lane by lane, as std::abs: the sign bit cleared.
template <int V>
[[gnu::always_inline]] inline void absolute(typename Lanes<V>::D& v) {
  typename Lanes<V>::I bits;
  std::memcpy(&bits, &v, sizeof v);
  bits &= 0x7FFFFFFFFFFFFFFFULL;
  std::memcpy(&v, &bits, sizeof v);
}

/// Phi, d and Gw as the step loop reads them: copied into the loop's own arrays when the order N
/// is known when compiling (so the compiler sees that storing the state leaves them alone and
/// keeps them in registers), else read where StepLoop points.
template <int N>
struct Coefficients {
  double phi[N * N], drive[N], gw[N];
  explicit Coefficients(const StepLoop& s) {
    std::copy(s.phi, s.phi + N * N, phi);
    std::copy(s.drive, s.drive + N, drive);
    std::copy(s.gw, s.gw + N, gw);
  }
};
template <>
struct Coefficients<0> {
  const double *phi, *drive, *gw;
  explicit Coefficients(const StepLoop& s) : phi(s.phi), drive(s.drive), gw(s.gw) {}
};

/// The order N of Coefficients<N>.
template <class C>
struct OrderOf;
template <int N>
struct OrderOf<Coefficients<N>> {
  static constexpr int value = N;
};

/// f(Coefficients<N>(s)) with N = s.n for the small orders (those advanceRangeOfOrder fixes
/// when compiling), N = 0 (the order known at run time) for the others.
template <class F>
void withOrderCoefficients(const StepLoop& s, F&& f) {
  switch (s.n) {
    case 1: return f(Coefficients<1>(s));
    case 2: return f(Coefficients<2>(s));
    case 3: return f(Coefficients<3>(s));
    case 4: return f(Coefficients<4>(s));
    case 5: return f(Coefficients<5>(s));
    case 6: return f(Coefficients<6>(s));
    case 7: return f(Coefficients<7>(s));
    case 8: return f(Coefficients<8>(s));
    default: return f(Coefficients<0>(s));
  }
}

/// xi_(k+1) of V experiments, the lanes of one vector (simulation.h, the order of the sums): u,
/// keys (their streams), cur, next point to the first of them, m apart from one state component
/// to the next; `increment` names the step's draw of the process variates (drawIncrement), which
/// are drawn here, in integer lanes, while the floating-point lanes do the sums. N > 0 is the
/// plant's order known when compiling (the loops unrolled), N = 0 one known at run time (n).
template <int V, int N, bool withW>
[[gnu::always_inline]] inline void advanceLanes(const Coefficients<N>& c, Eigen::Index n, Eigen::Index m, double aw,
                                                const double* __restrict u, const std::uint64_t* __restrict keys,
                                                std::uint64_t increment, const double* __restrict cur,
                                                double* __restrict next) {
  using D = typename Lanes<V>::D;
  using I = typename Lanes<V>::I;
  if constexpr (N > 0) n = N;
  D uv, w;
  load(uv, u);
  if constexpr (withW) {
    I key;
    std::memcpy(&key, keys, sizeof key);
    D xi;
    uniformVariateLanes(key, increment, xi);
    D a = uv;
    absolute<V>(a);
    w = aw * (a * xi);
  }
  // Component i of xi_(k+1): its sum in the order of simulation.h.
  const auto component = [&](Eigen::Index i) {
    D acc = c.drive[i] * uv;
    if constexpr (withW) acc = acc + c.gw[i] * w;
    for (Eigen::Index l = 0; l < n; ++l) {
      D x;
      load(x, cur + l * m);
      acc = acc + c.phi[i * n + l] * x;
    }
    store(next + i * m, acc);
  };
  if constexpr (N > 0) {
    for (Eigen::Index i = 0; i < N; ++i) component(i);
  } else {
    // An order known at run time: kRows components at once, each the same sum as component(i),
    // so that their chains of dependent additions run side by side (one alone waits for each
    // addition: the order-50 plant took twice as long as before the loop was vectorised) and
    // each load of the state serves kRows of them.
    constexpr int kRows = 4;
    Eigen::Index i = 0;
    for (; i + kRows <= n; i += kRows) {
      D acc[kRows];
      for (int r = 0; r < kRows; ++r) {
        acc[r] = c.drive[i + r] * uv;
        if constexpr (withW) acc[r] = acc[r] + c.gw[i + r] * w;
      }
      for (Eigen::Index l = 0; l < n; ++l) {
        D x;
        load(x, cur + l * m);
        for (int r = 0; r < kRows; ++r) acc[r] = acc[r] + c.phi[(i + r) * n + l] * x;
      }
      for (int r = 0; r < kRows; ++r) store(next + (i + r) * m, acc[r]);
    }
    for (; i < n; ++i) component(i);
  }
}

/// One step of all m experiments, V at a time (m >= V); the last block ends at experiment m.
template <int V, int N, bool withW>
[[gnu::always_inline]] inline void advanceBlocks(const Coefficients<N>& c, Eigen::Index n, Eigen::Index m, double aw,
                                                 const double* u, const std::uint64_t* keys, std::uint64_t increment,
                                                 const double* cur, double* next) {
  const auto lanes = [&](Eigen::Index j) {
    advanceLanes<V, N, withW>(c, n, m, aw, u + j, keys + j, increment, cur + j, next + j);
  };
  Eigen::Index j = 0;
  for (; j + V <= m; j += V) lanes(j);
  if (j < m) lanes(m - V);
}

/// Steps k0..k1-1: xi_(k0) in s.cur to xi_(k1) in s.cur, in blocks of one vector of V lanes
/// (measured as fast as, or faster than, blocks of two to four vectors).
template <int V, int N, bool withW>
[[gnu::always_inline]] inline void advanceRange(StepLoop& s, Eigen::Index k0, Eigen::Index k1) {
  const Eigen::Index n = s.n, m = s.m;
  const double aw = s.aw;
  const std::uint64_t* keys = s.keys;
  double* cur = s.cur;
  double* next = s.next;
  const auto steps = [&](const auto& c, auto advance) {
    for (Eigen::Index k = k0; k < k1; ++k) {
      const std::uint64_t increment =
          withW ? drawIncrement(Channel::process, static_cast<std::uint64_t>(k / s.holdSteps)) : 0;
      advance(c, s.U + k * m, increment, cur, next);
      std::swap(cur, next);
    }
  };
  if (m >= V) {
    steps(Coefficients<N>(s), [&](const Coefficients<N>& c, const double* u, std::uint64_t increment, const double* x, double* xn) {
      advanceBlocks<V, N, withW>(c, n, m, aw, u, keys, increment, x, xn);
    });
  } else {  // fewer experiments than lanes (the shifted design's 1 + r): two at a time
    steps(Coefficients<0>(s), [&](const Coefficients<0>& c, const double* u, std::uint64_t increment, const double* x, double* xn) {
      advanceBlocks<2, 0, withW>(c, n, m, aw, u, keys, increment, x, xn);
    });
  }
  s.cur = cur;
  s.next = next;
}

/// advanceRange with the plant's order fixed when compiling, for the small orders.
template <int V, bool withW>
[[gnu::always_inline]] inline void advanceRangeOfOrder(StepLoop& s, Eigen::Index k0, Eigen::Index k1) {
  switch (s.n) {
    case 1: return advanceRange<V, 1, withW>(s, k0, k1);
    case 2: return advanceRange<V, 2, withW>(s, k0, k1);
    case 3: return advanceRange<V, 3, withW>(s, k0, k1);
    case 4: return advanceRange<V, 4, withW>(s, k0, k1);
    case 5: return advanceRange<V, 5, withW>(s, k0, k1);
    case 6: return advanceRange<V, 6, withW>(s, k0, k1);
    case 7: return advanceRange<V, 7, withW>(s, k0, k1);
    case 8: return advanceRange<V, 8, withW>(s, k0, k1);
    default: return advanceRange<V, 0, withW>(s, k0, k1);
  }
}

using RangeFunction = void (*)(StepLoop&, Eigen::Index, Eigen::Index);

// One function per instruction set and disturbance: the same source, compiled for each set.
template <bool withW>
void rangeSse2(StepLoop& s, Eigen::Index k0, Eigen::Index k1) { advanceRangeOfOrder<2, withW>(s, k0, k1); }
#if KOOPINV_X86_PATHS
template <bool withW>
[[gnu::target("avx2")]] void rangeAvx2(StepLoop& s, Eigen::Index k0, Eigen::Index k1) {
  advanceRangeOfOrder<4, withW>(s, k0, k1);
}
template <bool withW>
[[gnu::target("avx512f,avx512dq")]] void rangeAvx512(StepLoop& s, Eigen::Index k0, Eigen::Index k1) {
  advanceRangeOfOrder<8, withW>(s, k0, k1);
}
#endif

RangeFunction rangeFunction(InstructionSet set, bool withW) {
  switch (set) {
#if KOOPINV_X86_PATHS
    case InstructionSet::avx512: return withW ? rangeAvx512<true> : rangeAvx512<false>;
    case InstructionSet::avx2: return withW ? rangeAvx2<true> : rangeAvx2<false>;
#else
    case InstructionSet::avx512:
    case InstructionSet::avx2: break;
#endif
    case InstructionSet::sse2: return withW ? rangeSse2<true> : rangeSse2<false>;
  }
  return withW ? rangeSse2<true> : rangeSse2<false>;
}

InstructionSet chosenInstructionSet(const std::optional<InstructionSet>& asked) {
  static const std::vector<InstructionSet> supported = supportedInstructionSets();
  if (!asked) return supported.back();
  if (std::find(supported.begin(), supported.end(), *asked) == supported.end())
    throw std::invalid_argument(std::string("simulateBatch: this machine does not run ") + instructionSetName(*asked));
  return *asked;
}


}  // namespace

BatchResult simulateBatch(const Plant& plant, const Discretisation& disc,
                          const BatchRequest& request) {
  if (request.inputs == nullptr) throw std::invalid_argument("simulateBatch: no inputs");
  const Eigen::MatrixXd& U = *request.inputs;
  const Eigen::Index n = plant.order();
  const Eigen::Index m = U.rows();
  const Eigen::Index last = request.steps;
  const Eigen::Index R = static_cast<Eigen::Index>(request.recordAt.size());
  if (last < 0 || U.cols() <= last || disc.Phi.rows() != n || plant.x0.size() != n)
    throw std::invalid_argument("simulateBatch: inconsistent sizes");
  for (Eigen::Index i = 0; i < R; ++i) {
    const Eigen::Index k = request.recordAt[static_cast<std::size_t>(i)];
    if (k < 0 || k > last || (i > 0 && k <= request.recordAt[static_cast<std::size_t>(i - 1)]))
      throw std::invalid_argument("simulateBatch: recorded grid indices must increase within the grid");
  }
  const Disturbance& dist = request.disturbance;
  const bool noisy = dist.active();
  Eigen::Index holdSteps = 1;
  if (noisy) {
    holdSteps = wholeSteps(dist.hold, disc.step);
    if (holdSteps < 1) throw std::invalid_argument("simulateBatch: hold must be a whole number of steps");
    if (static_cast<Eigen::Index>(request.streams.size()) != m)
      throw std::invalid_argument("simulateBatch: one stream per experiment is needed");
  }
  const bool withW = dist.w != 0.0;
  const RangeFunction advance = rangeFunction(chosenInstructionSet(request.instructionSet), withW);
  const double bound = request.divergenceBound;
  const bool checkDivergence = std::isfinite(bound);

  BatchResult result;
  result.measured.resize(m, R);
  result.clean.resize(m, R);
  if (m == 0) return result;

  // The loop runs on xi_k = x_k - Gr u_k (simulation.h). Everything it touches is allocated here.
  const Eigen::VectorXd drive = disc.Phi * disc.inputNext + disc.inputNow;
  const double feedthrough = plant.C.dot(disc.inputNext);
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> phi = disc.Phi;
  Eigen::MatrixXd X(m, n);  // X(j, l) at l m + j
  for (Eigen::Index j = 0; j < m; ++j)
    X.row(j) = (plant.x0 - disc.inputNext * U(j, 0)).transpose();
  Eigen::MatrixXd Xn(m, n);

  StepLoop s;
  s.n = n;
  s.m = m;
  s.phi = phi.data();
  s.drive = drive.data();
  s.gw = disc.disturbance.data();
  s.aw = dist.w;
  s.U = U.data();
  s.cur = X.data();
  s.next = Xn.data();
  s.keys = request.streams.data();
  s.holdSteps = holdSteps;

  // The output y = C x + h at grid index k, recorded and checked; false when it diverged.
  Eigen::Index next = 0;  // next recorded index
  const auto output = [&](Eigen::Index k, const double* state) {
    const bool record = next < R && request.recordAt[static_cast<std::size_t>(next)] == k;
    if (!record && !checkDivergence) return true;
    const std::uint64_t draw = static_cast<std::uint64_t>(k / holdSteps);
    for (Eigen::Index j = 0; j < m; ++j) {
      const double u = U(j, k);
      double y = feedthrough * u;
      for (Eigen::Index l = 0; l < n; ++l) y += plant.C(l) * state[l * m + j];
      double measured = y;
      if (dist.h != 0.0) {
        const double xi = uniformVariate(request.streams[static_cast<std::size_t>(j)], Channel::measurement, draw);
        measured += dist.h * std::abs(y) * xi;
      }
      if (checkDivergence &&
          (!std::isfinite(measured) || !std::isfinite(u) || std::abs(u) > bound || std::abs(measured) > bound)) {
        result.diverged = true;
        result.divergedAt = k;
        return false;
      }
      if (record) {
        result.measured(j, next) = measured;
        result.clean(j, next) = y;
      }
    }
    if (record) ++next;
    return true;
  };

  if (m == 1) {
    // One experiment (tracking, the rig): no lanes to fill, one step at a time. Each step waits
    // for the one before, so for the small orders the state is kept in local arrays (registers)
    // rather than in the buffers, whose pointers the output would reload.
    const auto steps = [&](const auto& c, auto disturbed) {
      constexpr int N = OrderOf<std::decay_t<decltype(c)>>::value;
      constexpr bool W = decltype(disturbed)::value;
      double local[2][N > 0 ? N : 1];
      double* cur = s.cur;
      double* nxt = s.next;
      if constexpr (N > 0) {
        std::copy(s.cur, s.cur + N, local[0]);
        cur = local[0];
        nxt = local[1];
      }
      for (Eigen::Index k = 0; output(k, cur) && k < last; ++k) {
        const std::uint64_t increment =
            W ? drawIncrement(Channel::process, static_cast<std::uint64_t>(k / holdSteps)) : 0;
        advanceLanes<1, N, W>(c, n, 1, s.aw, s.U + k, s.keys, increment, cur, nxt);
        std::swap(cur, nxt);
      }
    };
    if (withW) {
      withOrderCoefficients(s, [&](const auto& c) { steps(c, std::true_type{}); });
    } else {
      withOrderCoefficients(s, [&](const auto& c) { steps(c, std::false_type{}); });
    }
    return result;
  }

  // Ranges of steps end where an output is needed (every step when divergence is checked).
  Eigen::Index k = 0;
  while (output(k, s.cur) && k < last) {
    Eigen::Index end = checkDivergence ? k + 1 : last;
    if (next < R) end = std::min(end, request.recordAt[static_cast<std::size_t>(next)]);
    advance(s, k, end);
    k = end;
  }
  return result;
}

BatchResult simulateInput(const Plant& plant, const Discretisation& disc, const Eigen::Ref<const Eigen::RowVectorXd>& u,
                          const Disturbance& disturbance, std::uint64_t stream, double divergenceBound) {
  if (u.size() < 1) throw std::invalid_argument("simulateInput: expected an input of at least one sample");
  const Eigen::MatrixXd inputs = u;
  BatchRequest request;
  request.inputs = &inputs;
  request.steps = inputs.cols() - 1;
  request.recordAt.resize(static_cast<std::size_t>(inputs.cols()));
  for (Eigen::Index k = 0; k < inputs.cols(); ++k) request.recordAt[static_cast<std::size_t>(k)] = k;
  request.disturbance = disturbance;
  request.streams = {stream};
  request.divergenceBound = divergenceBound;
  return simulateBatch(plant, disc, request);
}

}  // namespace koopinv
