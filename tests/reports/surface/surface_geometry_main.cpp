// SPDX-License-Identifier: GPL-3.0-or-later
// The main() of the GL-free tests of reports/surface: the layout measures text, so it chooses
// the offscreen platform unless one is set, constructs the QGuiApplication and registers the
// bundled fonts before any test runs. Nothing here makes a GL context.
#include <gtest/gtest.h>

#include <QGuiApplication>

#include "reports/base/style.h"

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  ::testing::InitGoogleTest(&argc, argv);
  QGuiApplication app(argc, argv);
  koopinv::reports::registerFonts();
  return RUN_ALL_TESTS();
}
