// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file ordered_work.h
/// Independent bodies on a WorkPool (core/work_pool.h) that may fail, with the failure a loop
/// would meet: body(0), body(1), ... run on the pool's threads; a body after one that has failed
/// is skipped, and the exception rethrown is that of the failing body of the smallest index,
/// whatever the threads and their timing. (A body before the first failure always runs: only
/// bodies after an index that failed are skipped, and the smallest failing index only falls.)

#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <vector>

#include "core/work_pool.h"

namespace koopinv::reports {

/// forEach(pool, count, body) with the failure of the first failing body (none: in order, on
/// the calling thread).
inline void forEachInOrder(WorkPool* pool, std::size_t count, const std::function<void(std::size_t)>& body) {
  std::vector<std::exception_ptr> errors(count);
  std::atomic<std::size_t> first{count};
  forEach(pool, count, [&](std::size_t i) {
    if (i > first.load()) return;
    try {
      body(i);
    } catch (...) {
      errors[i] = std::current_exception();
      std::size_t seen = first.load();
      while (i < seen && !first.compare_exchange_weak(seen, i)) {
      }
    }
  });
  if (first.load() < count) std::rethrow_exception(errors[first.load()]);
}

}  // namespace koopinv::reports
