// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// A program run to its end as a child of the test, with what the kernel measured of that child
/// alone (wait4): its peak resident memory and its wall time. Output goes to files, so a child
/// that writes much cannot block on a full pipe.

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <QByteArray>
#include <QFile>
#include <QString>
#include <QStringList>

extern char** environ;

namespace koopinv::testing {

struct ChildUsage {
  int exitCode = -1;       ///< -1 when the child did not exit normally
  long maxRssBytes = 0;    ///< ru_maxrss of the child
  double seconds = 0.0;    ///< from spawn to exit
  QByteArray out, err;
};

/// Runs `program arguments` in `directory`, stdout and stderr into files there.
inline ChildUsage runMeasured(const QString& program, const QStringList& arguments, const QString& directory) {
  const std::string outPath = (directory + QStringLiteral("/child.out")).toStdString();
  const std::string errPath = (directory + QStringLiteral("/child.err")).toStdString();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> words{program.toStdString()};
  for (const QString& a : arguments) words.push_back(a.toStdString());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const std::string cwd = directory.toStdString();
  const std::string previous = std::filesystem::current_path().string();
  EXPECT_EQ(chdir(cwd.c_str()), 0);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, words[0].c_str(), &actions, nullptr, argv.data(), environ);
  EXPECT_EQ(chdir(previous.c_str()), 0);
  posix_spawn_file_actions_destroy(&actions);
  ChildUsage usage;
  if (spawned != 0) {
    ADD_FAILURE() << "cannot start " << words[0];
    return usage;
  }
  int status = 0;
  rusage resources{};
  EXPECT_EQ(wait4(pid, &status, 0, &resources), pid);
  usage.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  usage.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  usage.maxRssBytes = resources.ru_maxrss * 1024L;  // Linux reports KiB
  QFile out(QString::fromStdString(outPath)), err(QString::fromStdString(errPath));
  if (out.open(QIODevice::ReadOnly)) usage.out = out.readAll();
  if (err.open(QIODevice::ReadOnly)) usage.err = err.readAll();
  return usage;
}

}  // namespace koopinv::testing
