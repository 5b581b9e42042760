// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/report/render_module_loader.h"

#include <dlfcn.h>

#include <QDir>
#include <QFileInfo>

#include "common/errors.h"
#include "common/version.h"

namespace koopinv::app {
namespace {

/// Where the RUNPATH points for this process: <directory of the executable>/../lib/koopinv.
QString expectedDirectory() {
  const QFileInfo executable(QStringLiteral("/proc/self/exe"));
  const QString binary = executable.canonicalFilePath();
  if (binary.isEmpty()) return QStringLiteral("$ORIGIN/../lib/koopinv");
  return QDir::cleanPath(QFileInfo(binary).absolutePath() + QStringLiteral("/../lib/koopinv"));
}

const reports::RenderModule* load() {
  const QString where = QDir(expectedDirectory()).filePath(QString::fromLatin1(kRenderModuleFile));
  void* handle = dlopen(kRenderModuleFile, RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    throw InputError{where, QStringLiteral("the drawing module, which every command that renders needs, could not be "
                                           "loaded (%1); expected %2 beside the koopinv binary's bin/ folder")
                                .arg(QString::fromLocal8Bit(dlerror()), QStringLiteral("lib/koopinv/%1").arg(kRenderModuleFile))};
  }
  // The module stays loaded for the life of the process: Qt's objects made by it live as long.
  using Entry = const reports::RenderModule* (*)();
  const auto entry = reinterpret_cast<Entry>(dlsym(handle, kRenderModuleSymbol));
  if (entry == nullptr) {
    throw InputError{where, QStringLiteral("not koopinv's drawing module: it has no symbol %1").arg(kRenderModuleSymbol)};
  }
  const reports::RenderModule* module = entry();
  if (module->abi != reports::kRenderModuleAbi) {
    throw InputError{where, QStringLiteral("the drawing module has interface %1, this koopinv expects %2: the binary and "
                                           "the module come from different builds")
                                .arg(module->abi)
                                .arg(reports::kRenderModuleAbi)};
  }
  if (module->codeVersion() != codeVersion()) {
    throw InputError{where, QStringLiteral("the drawing module was built from %1, this koopinv from %2: install both from "
                                           "one build")
                                .arg(module->codeVersion(), codeVersion())};
  }
  return module;
}

}  // namespace

const reports::RenderModule& renderModule() {
  static const reports::RenderModule* const module = load();
  return *module;
}

}  // namespace koopinv::app
