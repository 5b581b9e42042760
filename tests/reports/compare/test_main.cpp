// SPDX-License-Identifier: GPL-3.0-or-later
// The main() of the tests of reports/compare: it chooses the offscreen platform unless one is
// set, builds the QApplication (QCustomPlot is a QWidget) and registers the bundled fonts.

#include <gtest/gtest.h>

#include <QApplication>

#include "reports/base/style.h"

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  ::testing::InitGoogleTest(&argc, argv);
  QApplication app(argc, argv);
  koopinv::reports::registerFonts();
  return RUN_ALL_TESTS();
}
