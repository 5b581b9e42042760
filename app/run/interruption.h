// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// SIGINT and SIGTERM as a request to stop: while an Interruption lives, the two signals are
/// blocked in the thread that made it (and in every thread it starts afterwards) and taken by a
/// watching thread of its own. The first signal calls `onFirst` (which asks the work to stop:
/// completed runs are kept, no partial run is stored); a second one ends the process at once
/// with 128 + the signal (SQLite's journal keeps the database whole even then).

#include <atomic>
#include <functional>
#include <thread>

#include <signal.h>

namespace koopinv::app {

class Interruption {
 public:
  /// Make it before starting the threads that do the work.
  explicit Interruption(std::function<void(int signal)> onFirst);
  ~Interruption();
  Interruption(const Interruption&) = delete;
  Interruption& operator=(const Interruption&) = delete;

  /// The first signal received (SIGINT or SIGTERM), or 0.
  int signal() const { return signal_.load(); }

 private:
  std::function<void(int)> onFirst_;
  std::atomic<int> signal_{0};
  int signals_ = -1;  ///< a signalfd of SIGINT and SIGTERM
  int wake_ = -1;     ///< an eventfd the destructor writes to end the watcher
  sigset_t previous_;
  std::thread watcher_;
};

/// "SIGINT" or "SIGTERM".
const char* signalName(int signal);

}  // namespace koopinv::app
