// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file work_pool.h
/// A fixed pool of threads that runs groups of independent bodies: body(i) for i = 0..count-1.
/// No mathematics lives here; it is how core spreads the experiments of one case (study.h) over
/// the cores. Results never depend on it: every body computes numbers that depend on i alone,
/// and the caller combines them in a fixed order.
///
///     forEach(count, body):                  // on the calling thread
///         open a group of `count` bodies      // the workers may claim any open group's bodies
///         while the group has an unstarted body: claim it, run it
///         until the group's running bodies have finished:
///             run unstarted bodies of groups they opened (nested), else wait
///         rethrow the first exception of a body, or throw Cancelled if a body was skipped
///
/// A caller only ever runs bodies of its own group and of the groups its bodies opened, so a
/// body may call forEach (nesting): the nested caller works on the nested group and waits only
/// for bodies that are running on other threads, which finish or nest further; nesting is
/// finite, so nothing waits forever. Helping the nested groups of its own bodies, work it waits
/// for anyway, keeps a caller busy while another thread's body of its group still nests.
///
/// threads = 1 has no workers: forEach runs body(0), body(1), ... on the caller, in order.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace koopinv {

/// Thrown by WorkPool::forEach when the pool was cancelled before all bodies ran.
struct Cancelled : std::exception {
  const char* what() const noexcept override;
};

class WorkPool {
 public:
  /// threads >= 1: threads - 1 workers plus the calling thread. Throws std::invalid_argument
  /// for threads < 1.
  explicit WorkPool(int threads);
  /// Joins the workers. No forEach may be running.
  ~WorkPool();
  WorkPool(const WorkPool&) = delete;
  WorkPool& operator=(const WorkPool&) = delete;

  int threads() const;

  /// Runs body(i) for i = 0..count-1, each exactly once, on the workers and the calling thread;
  /// returns when all have finished. Nested calls from inside a body are allowed: a caller that
  /// waits for its own group runs only its own group's queued bodies, and those of the groups
  /// its group's bodies opened (it never picks up an unrelated long body), so nesting never
  /// deadlocks. When a body throws, the remaining bodies
  /// of that group that have not started are skipped and the first exception is rethrown after
  /// the group's running bodies have finished.
  void forEach(std::size_t count, const std::function<void(std::size_t)>& body);

  /// From any thread (also from a signal-watching thread): bodies not yet started are skipped,
  /// and every forEach that skipped a body throws Cancelled once its running bodies have
  /// finished. Permanent: later forEach calls skip every body. It only sets a flag, so it is
  /// also safe in an asynchronous signal handler.
  void cancel();
  bool cancelled() const;

 private:
  struct Group;

  /// Claims the next unstarted body of `group` (the lock held), or closes the group and returns
  /// false when it has none left, a body threw, or the pool was cancelled.
  bool claim(Group& group, std::size_t& index);
  /// Runs body `index` of `group` with the lock released, and records its exception.
  void run(Group& group, std::size_t index, std::unique_lock<std::mutex>& lock);
  void close(Group& group);
  /// The newest open group opened, directly or not, by a body of `group` (the lock held).
  Group* openDescendant(const Group& group) const;
  void work();

  int threads_;
  std::atomic<bool> cancelled_{false};
  std::mutex mutex_;
  std::condition_variable workAvailable_;  ///< a group was opened, or the pool stops
  std::condition_variable groupDone_;      ///< a group's last running body finished
  std::vector<Group*> open_;               ///< groups with unstarted bodies, oldest first
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

/// pool->forEach(count, body), or body(0), body(1), ... on the caller when there is no pool.
void forEach(WorkPool* pool, std::size_t count, const std::function<void(std::size_t)>& body);

/// forEach(pool, count, body) for bodies that may fail, with the failure a loop would meet: a
/// body after one that has failed is skipped, and the exception rethrown is that of the failing
/// body of the smallest index, whatever the threads and their timing. (A body before the first
/// failure always runs: only bodies after an index that failed are skipped, and the smallest
/// failing index only falls.)
void forEachInOrder(WorkPool* pool, std::size_t count, const std::function<void(std::size_t)>& body);

}  // namespace koopinv
