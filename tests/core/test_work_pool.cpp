// SPDX-License-Identifier: GPL-3.0-or-later
// The pool that spreads a case's experiments over the cores (work_pool.h): every body runs
// exactly once, on one thread in order when there is one, nested groups three deep finish with
// 1, 2 and 4 threads, the first exception of a group is rethrown and its unstarted bodies are
// skipped, cancel from another thread skips what has not started, and every thread waiting in a
// nested group at once does not deadlock.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/work_pool.h"

namespace koopinv {
namespace {

TEST(WorkPool, RefusesLessThanOneThread) {
  EXPECT_THROW(WorkPool(0), std::invalid_argument);
  EXPECT_EQ(WorkPool(3).threads(), 3);
}

TEST(WorkPool, RunsEveryIndexExactlyOnce) {
  for (const int threads : {1, 2, 3, 4}) {
    WorkPool pool(threads);
    for (const std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{1000}}) {
      std::vector<std::atomic<int>> runs(count);
      pool.forEach(count, [&](std::size_t i) { runs[i].fetch_add(1); });
      for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(runs[i].load(), 1) << threads << " threads, index " << i;
    }
  }
}

TEST(WorkPool, OneThreadRunsInOrderOnTheCaller) {
  WorkPool pool(1);
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<std::size_t> order;
  pool.forEach(5, [&](std::size_t i) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
}

TEST(WorkPool, UsesTheWorkersAndTheCaller) {
  WorkPool pool(3);
  std::mutex mutex;
  std::set<std::thread::id> seen;
  std::atomic<int> arrived{0};
  // Three bodies that wait for each other can only finish when three threads run them at once.
  pool.forEach(3, [&](std::size_t) {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      seen.insert(std::this_thread::get_id());
    }
    arrived.fetch_add(1);
    while (arrived.load() < 3) std::this_thread::yield();
  });
  EXPECT_EQ(seen.size(), 3u);
}

TEST(WorkPool, NestsThreeDeep) {
  for (const int threads : {1, 2, 4}) {
    WorkPool pool(threads);
    constexpr std::size_t a = 5, b = 4, c = 6;
    std::vector<std::atomic<int>> runs(a * b * c);
    pool.forEach(a, [&](std::size_t i) {
      pool.forEach(b, [&](std::size_t j) {
        pool.forEach(c, [&](std::size_t k) { runs[(i * b + j) * c + k].fetch_add(1); });
      });
    });
    for (std::size_t n = 0; n < runs.size(); ++n) EXPECT_EQ(runs[n].load(), 1) << threads << " threads, body " << n;
  }
}

TEST(WorkPool, NoDeadlockWhenEveryThreadWaitsInANestedGroup) {
  // As many outer bodies as threads, each held until all have started: then every thread is
  // inside an outer body, and each opens a nested group and waits for it.
  for (const int threads : {1, 2, 4}) {
    WorkPool pool(threads);
    std::atomic<int> started{0};
    std::atomic<int> inner{0};
    const std::size_t outer = static_cast<std::size_t>(threads);
    pool.forEach(outer, [&](std::size_t) {
      started.fetch_add(1);
      while (started.load() < threads) std::this_thread::yield();
      pool.forEach(16, [&](std::size_t) {
        pool.forEach(3, [&](std::size_t) { inner.fetch_add(1); });
      });
    });
    EXPECT_EQ(inner.load(), threads * 16 * 3);
  }
}

TEST(WorkPool, AWaitingCallerHelpsTheGroupsItsBodiesOpened) {
  // Body 1 opens a nested group of slow bodies; whichever thread ran the quick body 0 (the caller
  // waiting for the outer group, or the worker) joins in, so the nested bodies use both threads.
  for (int round = 0; round < 5; ++round) {
    WorkPool pool(2);
    std::mutex mutex;
    std::set<std::thread::id> seen;
    pool.forEach(2, [&](std::size_t i) {
      if (i == 0) return;
      pool.forEach(20, [&](std::size_t) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        const std::lock_guard<std::mutex> lock(mutex);
        seen.insert(std::this_thread::get_id());
      });
    });
    EXPECT_EQ(seen.size(), 2u) << "round " << round;
  }
}

TEST(WorkPool, AWaitingCallerRunsOnlyItsOwnGroup) {
  // While a thread waits in a nested forEach, it must not start another outer body.
  for (const int threads : {2, 4}) {
    WorkPool pool(threads);
    thread_local bool insideNested = false;
    std::atomic<int> violations{0};
    pool.forEach(40, [&](std::size_t) {
      if (insideNested) violations.fetch_add(1);
      insideNested = true;
      pool.forEach(4, [&](std::size_t) { std::this_thread::sleep_for(std::chrono::microseconds(300)); });
      insideNested = false;
    });
    EXPECT_EQ(violations.load(), 0) << threads << " threads";
  }
}

TEST(WorkPool, RethrowsTheFirstExceptionAndSkipsUnstartedBodies) {
  for (const int threads : {1, 2, 4}) {
    WorkPool pool(threads);
    std::atomic<int> ran{0};
    try {
      pool.forEach(1000, [&](std::size_t i) {
        ran.fetch_add(1);
        if (i == 3) throw std::runtime_error("body 3");
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      });
      ADD_FAILURE() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "body 3");
    }
    EXPECT_LT(ran.load(), 1000) << threads << " threads";
    if (threads == 1) {
      EXPECT_EQ(ran.load(), 4);  // in order: 0..3, then nothing
    }
    // The pool is still usable.
    std::atomic<int> after{0};
    pool.forEach(10, [&](std::size_t) { after.fetch_add(1); });
    EXPECT_EQ(after.load(), 10);
  }
}

TEST(ForEachInOrder, ThrowsTheFailureALoopWouldMeetWithAnyThreads) {
  // Bodies 5, 9 and 13 fail, 9 first in time when it can: the failure of 5 is the one thrown,
  // every body before it ran, and no body after 5 that had not started is needed.
  for (const int threads : {0, 1, 2, 4}) {
    std::unique_ptr<WorkPool> pool = threads > 0 ? std::make_unique<WorkPool>(threads) : nullptr;
    for (int round = 0; round < 20; ++round) {
      std::vector<std::atomic<int>> ran(40);
      try {
        forEachInOrder(pool.get(), ran.size(), [&](std::size_t i) {
          ran[i] = 1;
          if (i == 5) std::this_thread::sleep_for(std::chrono::microseconds(200));
          if (i == 5 || i == 9 || i == 13) throw std::runtime_error("body " + std::to_string(i));
        });
        ADD_FAILURE() << "no exception";
      } catch (const std::runtime_error& error) {
        EXPECT_STREQ(error.what(), "body 5") << threads << " threads";
      }
      for (std::size_t i = 0; i <= 5; ++i) EXPECT_EQ(ran[i].load(), 1) << i << ", " << threads << " threads";
      if (threads <= 1) {
        for (std::size_t i = 6; i < ran.size(); ++i) EXPECT_EQ(ran[i].load(), 0) << i;  // a loop stops at 5
      }
    }
  }
  int sum = 0;
  forEachInOrder(nullptr, 4, [&](std::size_t i) { sum += static_cast<int>(i); });
  EXPECT_EQ(sum, 6);
}

TEST(WorkPool, ANestedExceptionReachesTheOuterCaller) {
  WorkPool pool(2);
  EXPECT_THROW(pool.forEach(4, [&](std::size_t i) {
                 pool.forEach(4, [&](std::size_t j) {
                   if (i == 2 && j == 1) throw std::logic_error("nested");
                 });
               }),
               std::logic_error);
}

TEST(WorkPool, CancelFromAnotherThreadSkipsWhatHasNotStarted) {
  for (const int threads : {1, 2, 4}) {
    WorkPool pool(threads);
    std::atomic<int> ran{0};
    std::thread canceller([&] {
      while (ran.load() < 5) std::this_thread::yield();
      pool.cancel();
    });
    EXPECT_THROW(pool.forEach(100000,
                              [&](std::size_t) {
                                ran.fetch_add(1);
                                std::this_thread::sleep_for(std::chrono::microseconds(100));
                              }),
                 Cancelled);
    canceller.join();
    EXPECT_TRUE(pool.cancelled());
    EXPECT_GE(ran.load(), 5);
    EXPECT_LT(ran.load(), 100000);
    // Once cancelled, a later group skips every body and says so.
    std::atomic<int> later{0};
    EXPECT_THROW(pool.forEach(3, [&](std::size_t) { later.fetch_add(1); }), Cancelled);
    EXPECT_EQ(later.load(), 0);
  }
}

TEST(WorkPool, CancelReachesNestedGroups) {
  WorkPool pool(2);
  std::atomic<int> ran{0};
  EXPECT_THROW(pool.forEach(50,
                            [&](std::size_t) {
                              pool.forEach(50, [&](std::size_t) {
                                if (ran.fetch_add(1) == 20) pool.cancel();
                              });
                            }),
               Cancelled);
  EXPECT_LT(ran.load(), 2500);
}

TEST(WorkPool, ACancelAfterEveryBodyStartedThrowsNothing) {
  WorkPool pool(2);
  std::atomic<int> ran{0};
  pool.forEach(2, [&](std::size_t i) {
    ran.fetch_add(1);
    if (i == 1) {
      while (ran.load() < 2) std::this_thread::yield();
      pool.cancel();  // both bodies have started: none is skipped
    }
  });
  EXPECT_EQ(ran.load(), 2);
}

}  // namespace
}  // namespace koopinv
