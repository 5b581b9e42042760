// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv plot through the binary: a stored entry's series drawn as PNG and PDF in the report's
// style, inspected by their pixels (the PDF rasterised by pdftoppm): the curves asked for are
// there and the others not, the bytes are the same every time, and bad input is refused with
// nothing written.

#include <gtest/gtest.h>

#include <QDir>
#include <QFileInfo>
#include <QImage>
#include <QTemporaryDir>

#include "tests/support/koopinv_process.h"
#include "tests/support/poppler.h"

namespace koopinv::testing {
namespace {

QStringList words(const QString& line) { return line.split(QLatin1Char(' '), Qt::SkipEmptyParts); }

/// Pixels of `image` within `tolerance` (per channel) of `colour`.
int pixelsOf(const QImage& image, QColor colour, int tolerance = 12) {
  int count = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QColor c = image.pixelColor(x, y);
      if (std::abs(c.red() - colour.red()) <= tolerance && std::abs(c.green() - colour.green()) <= tolerance &&
          std::abs(c.blue() - colour.blue()) <= tolerance)
        ++count;
    }
  return count;
}

const QColor kInput{0, 114, 178};     // u, the style's input colour (reports/base/style.h)
const QColor kMeasured{86, 180, 233}; // y

class PlotCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(dir_.isValid());
    const Outcome run = koopinvIn(dir_.path(), words(QStringLiteral("run paper-disturbed generalization --no-report --db r.sqlite")));
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  }
  Outcome plot(const QString& arguments) const { return koopinvIn(dir_.path(), words(QStringLiteral("plot --db r.sqlite ") + arguments)); }
  QString path(const QString& name) const { return dir_.filePath(name); }
  QTemporaryDir dir_;
};

TEST_F(PlotCli, APngShowsTheSeriesAskedForAndOnlyThose) {
  ASSERT_EQ(plot(QStringLiteral("1 --series u -o u.png")).exitCode, 0);
  ASSERT_EQ(plot(QStringLiteral("1 --series y_d,y -o y.png")).exitCode, 0);
  const QImage u(path(QStringLiteral("u.png"))), y(path(QStringLiteral("y.png")));
  ASSERT_EQ(u.size(), QSize(1600, 1000));
  ASSERT_EQ(y.size(), QSize(1600, 1000));
  // u's curve over 100 s of the grid is thousands of pixels of its colour; without it, only a
  // legend's worth would be (none here).
  EXPECT_GT(pixelsOf(u, kInput), 3000);
  EXPECT_LT(pixelsOf(y, kInput), 50);
  EXPECT_GT(pixelsOf(y, kMeasured), 3000);
  EXPECT_LT(pixelsOf(u, kMeasured), 50);
  // The same figure twice: the same bytes.
  ASSERT_EQ(plot(QStringLiteral("1 --series u -o u2.png")).exitCode, 0);
  QFile a(path(QStringLiteral("u.png"))), b(path(QStringLiteral("u2.png")));
  ASSERT_TRUE(a.open(QIODevice::ReadOnly) && b.open(QIODevice::ReadOnly));
  EXPECT_EQ(a.readAll(), b.readAll());
}

TEST_F(PlotCli, APdfIsOneVectorPageOfTheFigureWithTheErrorInAPanelOfItsOwn) {
  const Outcome ok = koopinvIn(dir_.path(), {QStringLiteral("plot"), QStringLiteral("--db"), QStringLiteral("r.sqlite"), QStringLiteral("2"),
                                             QStringLiteral("--case"), QStringLiteral("multisine per-basis / fast step"),
                                             QStringLiteral("--series"), QStringLiteral("y_d,y,u,error"), QStringLiteral("-o"),
                                             QStringLiteral("f.pdf")});
  ASSERT_EQ(ok.exitCode, 0) << ok.err.toStdString();
  const auto info = pdfInfo(path(QStringLiteral("f.pdf")));
  EXPECT_EQ(info.at(QStringLiteral("Pages")), QStringLiteral("1"));
  EXPECT_TRUE(info.at(QStringLiteral("Page size")).startsWith(QStringLiteral("600 x 375 pts")));
  const QStringList text = pageTexts(path(QStringLiteral("f.pdf")));
  ASSERT_EQ(text.size(), 1);
  EXPECT_TRUE(text[0].contains(QStringLiteral("generalization run 2: multisine per-basis / fast step"))) << text[0].toStdString();
  EXPECT_TRUE(text[0].contains(QStringLiteral("y - y_d")));
  EXPECT_TRUE(text[0].contains(QStringLiteral("error")));  // the second panel's axis
  const std::vector<QImage> pages = rasterise(path(QStringLiteral("f.pdf")), 96, dir_.path());
  ASSERT_EQ(pages.size(), 1u);
  EXPECT_GT(pixelsOf(pages[0], kInput, 30), 500);
}

TEST_F(PlotCli, BadInputIsRefusedWithNothingWritten) {
  const struct {
    QStringList arguments;
    QString message;
  } cases[] = {
      {{QStringLiteral("1"), QStringLiteral("-o"), QStringLiteral("x.svg")}, QStringLiteral("-o: expected a .png or .pdf file, got 'x.svg'")},
      {{QStringLiteral("1"), QStringLiteral("--series"), QStringLiteral("y,v"), QStringLiteral("-o"), QStringLiteral("x.png")},
       QStringLiteral("--series: unknown series 'v' (expected y_d, y, y_clean, u, error, clean_error)")},
      {{QStringLiteral("2"), QStringLiteral("-o"), QStringLiteral("x.png")},
       QStringLiteral("plot: run 2 has 27 entries; --case LABEL: expected one of them")},
      {{QStringLiteral("2"), QStringLiteral("--case"), QStringLiteral("nothing"), QStringLiteral("-o"), QStringLiteral("x.png")},
       QStringLiteral("--case: run 2 has no entry 'nothing' (its entries: sine-trained (paper) / smooth step, ")},
      {{QStringLiteral("9"), QStringLiteral("-o"), QStringLiteral("x.png")}, QStringLiteral("run 9")},
      {{QStringLiteral("1")}, QStringLiteral("plot: -o FILE: expected the figure's file, .png or .pdf")},
      {{QStringLiteral("1"), QStringLiteral("-o"), QStringLiteral("no/such/folder/x.png")}, QStringLiteral("no/such/folder")},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.arguments.join(QLatin1Char(' ')).toStdString());
    const Outcome outcome = koopinvIn(dir_.path(), QStringList{QStringLiteral("plot"), QStringLiteral("--db"), QStringLiteral("r.sqlite")} + c.arguments);
    EXPECT_EQ(outcome.exitCode, 2);
    EXPECT_TRUE(QString::fromUtf8(outcome.err).contains(c.message)) << outcome.err.toStdString();
    EXPECT_FALSE(QFileInfo::exists(path(QStringLiteral("x.png"))));
    EXPECT_FALSE(QFileInfo::exists(path(QStringLiteral("x.svg"))));
  }
}

}  // namespace
}  // namespace koopinv::testing
