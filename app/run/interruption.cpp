// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/run/interruption.h"

#include <cerrno>
#include <cstdint>
#include <stdexcept>

#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <sys/signalfd.h>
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
  // The watcher sleeps until a signal comes or the destructor wakes it: no polling, so that a
  // command ends as soon as its work does.
  signals_ = signalfd(-1, &set, SFD_CLOEXEC);
  wake_ = eventfd(0, EFD_CLOEXEC);
  if (signals_ < 0 || wake_ < 0) {
    if (signals_ >= 0) close(signals_);
    if (wake_ >= 0) close(wake_);
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
    throw std::runtime_error("cannot watch for SIGINT and SIGTERM (signalfd, eventfd)");
  }
  watcher_ = std::thread([this] {
    for (;;) {
      pollfd fds[2] = {{signals_, POLLIN, 0}, {wake_, POLLIN, 0}};
      if (poll(fds, 2, -1) < 0) continue;  // EINTR
      if (fds[1].revents != 0) return;
      signalfd_siginfo info;
      if ((fds[0].revents & POLLIN) == 0 || read(signals_, &info, sizeof info) != static_cast<ssize_t>(sizeof info)) continue;
      const int received = static_cast<int>(info.ssi_signo);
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
  const std::uint64_t one = 1;
  while (write(wake_, &one, sizeof one) < 0 && errno == EINTR) {
  }
  watcher_.join();
  close(signals_);
  close(wake_);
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
