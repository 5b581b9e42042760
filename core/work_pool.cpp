// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/work_pool.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <stdexcept>
#include <vector>

namespace koopinv {

const char* Cancelled::what() const noexcept { return "cancelled"; }

namespace {
/// The group whose body this thread is running, innermost (of any pool); nullptr outside bodies.
thread_local const void* currentGroup = nullptr;
}  // namespace

/// One forEach call. Every field but `parent` is guarded by the pool's mutex.
struct WorkPool::Group {
  const WorkPool* pool = nullptr;
  const Group* parent = nullptr;  ///< the group whose body opened this one; it outlives this group
  const std::function<void(std::size_t)>* body = nullptr;
  std::size_t count = 0;
  std::size_t next = 0;     ///< the first unstarted body
  std::size_t running = 0;  ///< bodies claimed and not finished
  bool open = true;         ///< listed in open_
  bool skipped = false;     ///< a body was skipped because the pool was cancelled
  std::exception_ptr error; ///< the first exception of a body
};

WorkPool::WorkPool(int threads) : threads_(threads) {
  if (threads < 1) throw std::invalid_argument("WorkPool: expected at least one thread");
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

WorkPool::~WorkPool() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  workAvailable_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

int WorkPool::threads() const { return threads_; }

void WorkPool::cancel() { cancelled_.store(true, std::memory_order_relaxed); }

bool WorkPool::cancelled() const { return cancelled_.load(std::memory_order_relaxed); }

void WorkPool::close(Group& group) {
  group.next = group.count;
  if (group.open) {
    open_.erase(std::find(open_.begin(), open_.end(), &group));
    group.open = false;
  }
}

bool WorkPool::claim(Group& group, std::size_t& index) {
  if (group.next < group.count && !group.error && cancelled()) {
    group.skipped = true;
    close(group);
  }
  if (group.next >= group.count || group.error) {
    close(group);
    return false;
  }
  index = group.next++;
  ++group.running;
  if (group.next == group.count) close(group);
  return true;
}

void WorkPool::run(Group& group, std::size_t index, std::unique_lock<std::mutex>& lock) {
  std::exception_ptr error;
  const void* outer = currentGroup;
  currentGroup = &group;
  lock.unlock();
  try {
    (*group.body)(index);
  } catch (...) {
    error = std::current_exception();
  }
  lock.lock();
  currentGroup = outer;
  if (error && !group.error) {
    group.error = error;
    close(group);  // the group's unstarted bodies are skipped
  }
  if (--group.running == 0 && group.next >= group.count) groupDone_.notify_all();
}

WorkPool::Group* WorkPool::openDescendant(const Group& group) const {
  for (auto it = open_.rbegin(); it != open_.rend(); ++it)
    for (const Group* g = (*it)->parent; g != nullptr; g = g->parent)
      if (g == &group) return *it;
  return nullptr;
}

void WorkPool::forEach(std::size_t count, const std::function<void(std::size_t)>& body) {
  if (count == 0) return;
  Group group;
  group.pool = this;
  group.body = &body;
  group.count = count;
  // Opened from a body of this pool: the group is that body's descendant.
  const auto* running = static_cast<const Group*>(currentGroup);
  if (running != nullptr && running->pool == this) group.parent = running;
  std::unique_lock<std::mutex> lock(mutex_);
  if (!workers_.empty()) {
    open_.push_back(&group);
    lock.unlock();
    workAvailable_.notify_all();
    groupDone_.notify_all();  // a caller waiting for an ancestor may help
    lock.lock();
  } else {
    group.open = false;  // no worker would look at it
  }
  std::size_t index = 0;
  while (claim(group, index)) run(group, index, lock);
  // While the group's last bodies run elsewhere, help the groups they opened (work the group
  // waits for in any case), never an unrelated group.
  while (group.running > 0) {
    Group* nested = openDescendant(group);
    if (nested != nullptr) {
      if (claim(*nested, index)) run(*nested, index, lock);
      continue;
    }
    groupDone_.wait(lock);
  }
  if (group.error) std::rethrow_exception(group.error);
  if (group.skipped) throw Cancelled();
}

void forEach(WorkPool* pool, std::size_t count, const std::function<void(std::size_t)>& body) {
  if (pool != nullptr) {
    pool->forEach(count, body);
    return;
  }
  for (std::size_t i = 0; i < count; ++i) body(i);
}

void forEachInOrder(WorkPool* pool, std::size_t count, const std::function<void(std::size_t)>& body) {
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

void WorkPool::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    workAvailable_.wait(lock, [&] { return stopping_ || !open_.empty(); });
    if (open_.empty()) return;  // stopping, and nothing left to start
    // The newest group first: a nested group is finished before more outer bodies start, which
    // keeps the memory of the bodies in flight bounded by the nesting depth.
    Group& group = *open_.back();
    std::size_t index = 0;
    if (claim(group, index)) run(group, index, lock);
  }
}

}  // namespace koopinv
