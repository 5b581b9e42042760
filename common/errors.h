// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file errors.h
/// The two kinds of rejected user input, shared by every layer above core: a value that cannot
/// be used (a study field, a file, a database, a measured CSV) and an invalid command line. Both
/// end a command with exit code 2 (app/cli/exit_codes.h).

#include <stdexcept>

#include <QString>

namespace koopinv {

/// Rejected user input. what() is `path: reason` (just the reason when there is no path); the
/// path names what was wrong: a JSON path (`identification.samples.count`), a file, a file and
/// line (`y.csv:12`), an option (`--case`) or a run (`run 3`).
class InputError : public std::runtime_error {
 public:
  InputError(const QString& path, const QString& reason);

  const QString& path() const { return path_; }
  const QString& reason() const { return reason_; }

 private:
  QString path_;
  QString reason_;
};

/// An invalid command line: the message, shown with a pointer to --help.
struct UsageError {
  QString message;
};

}  // namespace koopinv
