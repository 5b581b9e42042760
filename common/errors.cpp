// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/errors.h"

namespace koopinv {

InputError::InputError(const QString& path, const QString& reason)
    : std::runtime_error((path.isEmpty() ? reason : path + QStringLiteral(": ") + reason).toStdString()),
      path_(path),
      reason_(reason) {}

}  // namespace koopinv
