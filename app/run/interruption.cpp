// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/run/interruption.h"

#include <ctime>

#include <pthread.h>
#include <unistd.h>

namespace koopinv::app {
namespace {

sigset_t stopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

Interruption::Interruption(std::function<void(int)> onFirst) : onFirst_(std::move(onFirst)) {
  const sigset_t set = stopSignals();
  pthread_sigmask(SIG_BLOCK, &set, &previous_);
  watcher_ = std::thread([this, set] {
    const timespec poll{0, 50'000'000};  // 50 ms: how soon the destructor's stop is seen
    while (!stop_.load()) {
      siginfo_t info;
      const int received = sigtimedwait(&set, &info, &poll);
      if (received <= 0) continue;
      int expected = 0;
      if (signal_.compare_exchange_strong(expected, received)) {
        if (onFirst_) onFirst_(received);
      } else {
        _exit(128 + received);  // asked twice: stop now
      }
    }
  });
}

Interruption::~Interruption() {
  stop_.store(true);
  watcher_.join();
  pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
}

const char* signalName(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a signal";
  }
}

}  // namespace koopinv::app
