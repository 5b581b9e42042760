// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/version.h"

#include "koopinv_version.h"

namespace koopinv {

QString softwareName() {
  return QStringLiteral("koopinv %1 (%2)").arg(QStringLiteral(KOOPINV_VERSION), QStringLiteral(KOOPINV_GIT_DESCRIBE));
}

QString codeVersion() { return QStringLiteral(KOOPINV_GIT_DESCRIBE); }

bool codeDirty() { return KOOPINV_GIT_DIRTY; }

}  // namespace koopinv
