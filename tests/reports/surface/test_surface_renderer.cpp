// SPDX-License-Identifier: GPL-3.0-or-later
// The OSMesa surface renderer (reports/surface/surface_renderer.h), checked on its real pixels:
// size, content, lighting, orientation, determinism within and across processes, the colour bar
// and the labels, holes, edge cases and invalid input. The report's figure against its layout
// is in test_surface_figure.cpp, the GL-free steps in test_surface_{ticks,mesh,layout}.cpp.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <QApplication>
#include <QCryptographicHash>
#include <QProcess>

#include "reports/base/style.h"
#include "reports/surface/surface_renderer.h"
#include "tests/reports/surface/surface_examples.h"
#include "tests/reports/surface/surface_pixels.h"

namespace koopinv::reports {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const QSize kSize(900, 560);

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v(n);
  for (int k = 0; k < n; ++k) v[k] = a + (b - a) * k / (n - 1);
  return v;
}

/// z(i, j) = f(x[j], y[i]) on an nx x ny grid over [0, 1]^2.
SurfaceData surface(int nx, int ny, const std::function<double(double, double)>& f, bool logZ = true) {
  SurfaceData d;
  d.x = linspace(0.0, 1.0, nx);
  d.y = linspace(0.0, 1.0, ny);
  d.z.resize(ny, nx);
  for (int i = 0; i < ny; ++i)
    for (int j = 0; j < nx; ++j) d.z(i, j) = f(d.x[j], d.y[i]);
  d.logZ = logZ;
  d.xLabel = "x";
  d.yLabel = "y";
  d.zLabel = "z";
  return d;
}

/// A bump of three decades centred at (cx, cy), log z.
SurfaceData bump(double cx = 0.5, double cy = 0.5, int n = 30) {
  return surface(n, n, [=](double x, double y) {
    return std::pow(10.0, -3.0 + 3.0 * std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / 0.08));
  });
}

using namespace koopinv::testing;

QByteArray pixelHash(const QImage& image) {
  QCryptographicHash hash(QCryptographicHash::Sha256);
  for (int y = 0; y < image.height(); ++y)
    hash.addData(QByteArrayView(reinterpret_cast<const char*>(image.constScanLine(y)), image.width() * 4));
  return hash.result().toHex();
}

// ---------------------------------------------------------------------------------------------
TEST(SurfaceRenderer, ImageHasRequestedSizeAndIsNotBlank) {
  const QImage image = renderSurface(bump(), kSize);
  ASSERT_EQ(image.size(), kSize);
  std::set<QRgb> colours;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) colours.insert(image.pixel(x, y));
  EXPECT_GT(colours.size(), 2000u);

  // The centre of the figure is the surface: mostly viridis-like pixels.
  const QRect centre(kSize.width() * 9 / 20, kSize.height() * 9 / 20, kSize.width() / 10, kSize.height() / 10);
  const MeshPixels m = meshPixels(image, centre);
  EXPECT_GT(m.count, 0.6 * centre.width() * centre.height());

  // The corners are background.
  for (const QPoint corner : {QPoint(0, 0), QPoint(kSize.width() - 12, 0), QPoint(0, kSize.height() - 12),
                              QPoint(kSize.width() - 12, kSize.height() - 12)})
    for (int dy = 0; dy < 12; ++dy)
      for (int dx = 0; dx < 12; ++dx) ASSERT_TRUE(isBackground(image.pixel(corner + QPoint(dx, dy)))) << corner.x() << "," << corner.y();
  // Every pixel is opaque.
  for (int y = 0; y < image.height(); y += 7)
    for (int x = 0; x < image.width(); x += 7) ASSERT_EQ(qAlpha(image.pixel(x, y)), 255);
}

TEST(SurfaceRenderer, LightingShadesCurvesButNotPlanes) {
  // A plane has one normal: one light factor (grid lines darken a minority of its pixels, so
  // the upper half of the distribution is flat). A bump's normals turn: its light varies.
  const QImage plane = renderSurface(surface(30, 30, [](double x, double y) { return x + 0.5 * y; }, false), kSize);
  const QImage curved = renderSurface(bump(), kSize);
  const MeshPixels p = meshPixels(plane), c = meshPixels(curved);
  ASSERT_GT(p.count, 10000);
  ASSERT_GT(c.count, 10000);
  const double planeSpread = (quantile(p.light, 0.9) - quantile(p.light, 0.5)) / quantile(p.light, 0.5);
  const double curvedSpread = (quantile(c.light, 0.9) - quantile(c.light, 0.1)) / quantile(c.light, 0.5);
  EXPECT_LT(planeSpread, 0.03);
  EXPECT_GT(curvedSpread, 0.25);
  // Not shaded at all would be a light factor of 1 everywhere, and the direction of the light
  // matters: planes tilted the opposite ways are lit differently.
  const QImage up = renderSurface(surface(8, 8, [](double x, double) { return x; }, false), kSize);
  const QImage down = renderSurface(surface(8, 8, [](double x, double) { return -x; }, false), kSize);
  const double lightUp = quantile(meshPixels(up).light, 0.75), lightDown = quantile(meshPixels(down).light, 0.75);
  EXPECT_GT(std::abs(lightUp - lightDown), 0.08) << lightUp << " vs " << lightDown;
  EXPECT_LT(std::max(lightUp, lightDown), 1.02);  // ambient + diffuse <= 1: no clipped colours
}

TEST(SurfaceRenderer, ImageIsNotUpsideDown) {
  // z grows with y, which runs away from the viewer: high (yellow) z lies above low (purple) z.
  const QImage image = renderSurface(surface(20, 20, [](double, double y) { return y; }, false), kSize);
  const MeshPixels m = meshPixels(image);
  double highRows = 0, lowRows = 0;
  long high = 0, low = 0;
  for (std::size_t k = 0; k < m.t.size(); ++k) {
    if (m.t[k] > 0.8) highRows += m.row[k], ++high;
    if (m.t[k] < 0.2) lowRows += m.row[k], ++low;
  }
  ASSERT_GT(high, 1000);
  ASSERT_GT(low, 1000);
  EXPECT_LT(highRows / high + 50.0, lowRows / low);
  // The title sits at the top.
  SurfaceData titled = bump();
  titled.title = "Title";
  const QImage t = renderSurface(titled, kSize);
  EXPECT_GT(darkPixels(t, QRect(0, 0, kSize.width(), kSize.height() / 15)), 50);
}

TEST(SurfaceRenderer, SameDataGivesIdenticalPixels) {
  const SurfaceData d = trackingErrorExample();
  const QImage a = renderSurface(d, kSize);
  const QImage b = renderSurface(d, kSize);
  EXPECT_EQ(differingPixels(a, b), 0);
  EXPECT_EQ(pixelHash(a), pixelHash(b));

  // Concurrent calls give the same pixels as sequential ones.
  QImage c, e;
  std::thread t1([&] { c = renderSurface(d, kSize); });
  std::thread t2([&] { e = renderSurface(bump(), kSize); });
  t1.join();
  t2.join();
  EXPECT_EQ(pixelHash(c), pixelHash(a));
  EXPECT_EQ(pixelHash(e), pixelHash(renderSurface(bump(), kSize)));
}

QImage hashReferenceImage() { return renderSurface(trackingErrorExample(), QSize(640, 400)); }

TEST(SurfaceRenderer, SamePixelsInAnotherProcess) {
  QProcess child;
  child.start(QCoreApplication::applicationFilePath(), {"--print-render-hash"});
  ASSERT_TRUE(child.waitForFinished(60000));
  ASSERT_EQ(child.exitCode(), 0) << child.readAllStandardError().toStdString();
  const QByteArray childHash = child.readAllStandardOutput().trimmed();
  EXPECT_EQ(childHash.size(), 64);
  EXPECT_EQ(childHash, pixelHash(hashReferenceImage()));
}

TEST(SurfaceRenderer, DifferentDataGivesDifferentImage) {
  const long total = long(kSize.width()) * kSize.height();
  const QImage centred = renderSurface(bump(0.5, 0.5), kSize);
  const QImage moved = renderSurface(bump(0.25, 0.7), kSize);
  EXPECT_GT(differingPixels(centred, moved), total / 10);

  // z times 10 in log: the same normalised surface one decade up. Only the z tick labels (on
  // the axis and the colour bar) change, and they must.
  SurfaceData scaled = bump(0.5, 0.5);
  scaled.z *= 10.0;
  const long labels = differingPixels(centred, renderSurface(scaled, kSize));
  EXPECT_GT(labels, 100);
  EXPECT_LT(labels, total / 30);
}

TEST(SurfaceRenderer, ColourBarRunsFromPurpleToYellow) {
  const QImage image = renderSurface(trackingErrorExample(), kSize);
  const QRect strip = colourBar(image);
  ASSERT_FALSE(strip.isNull());
  EXPECT_GT(strip.left(), kSize.width() * 3 / 4);  // right of the plot
  EXPECT_GE(strip.width(), 8);
  const MeshPixels bar = meshPixels(image, strip);
  ASSERT_GT(bar.count, 0.5 * kSize.height() * strip.width());
  const std::size_t top = std::min_element(bar.row.begin(), bar.row.end()) - bar.row.begin();
  const std::size_t bottom = std::max_element(bar.row.begin(), bar.row.end()) - bar.row.begin();
  EXPECT_GT(bar.t[top], 0.95);
  EXPECT_LT(bar.t[bottom], 0.05);
  EXPECT_GT(bar.row[bottom] - bar.row[top], kSize.height() / 2);
  // The colour bar is not lit: pure viridis, light factor 1.
  EXPECT_NEAR(quantile(bar.light, 0.5), 1.0, 0.02);
  // Its tick labels are text to its right.
  EXPECT_GT(darkPixels(image, QRect(strip.right() + 2, 0, image.width() - strip.right() - 2, image.height())), 200);
}

TEST(SurfaceRenderer, TitleAndLabelsAreDrawn) {
  SurfaceData d = trackingErrorExample();
  const QImage titled = renderSurface(d, kSize);
  d.title.clear();
  const QImage untitled = renderSurface(d, kSize);
  const QRect titleBand(kSize.width() / 4, 0, kSize.width() / 2, kSize.height() / 15);
  EXPECT_GT(darkPixels(titled, titleBand), 100);
  EXPECT_EQ(darkPixels(untitled, titleBand), 0);

  SurfaceData bare = d;
  bare.xLabel.clear();
  bare.yLabel.clear();
  bare.zLabel.clear();
  EXPECT_GT(differingPixels(untitled, renderSurface(bare, kSize)), 500);

  // Tick labels follow the coordinates: the same surface over another x range.
  SurfaceData other = d;
  for (double& x : other.x) x *= 10.0;
  const long ticks = differingPixels(untitled, renderSurface(other, kSize));
  EXPECT_GT(ticks, 100);
}

TEST(SurfaceRenderer, NothingIsClippedAtTheBorder) {
  for (const QSize size : {QSize(1600, 1000), QSize(800, 500), QSize(640, 640), QSize(400, 250)}) {
    const QImage image = renderSurface(trackingErrorExample(), size);
    for (int x = 0; x < size.width(); ++x) {
      ASSERT_TRUE(isBackground(image.pixel(x, 0))) << size.width() << " top " << x;
      ASSERT_TRUE(isBackground(image.pixel(x, size.height() - 1))) << size.width() << " bottom " << x;
    }
    for (int y = 0; y < size.height(); ++y) {
      ASSERT_TRUE(isBackground(image.pixel(0, y))) << size.width() << " left " << y;
      ASSERT_TRUE(isBackground(image.pixel(size.width() - 1, y))) << size.width() << " right " << y;
    }
  }
}

TEST(SurfaceRenderer, HolesLeaveBackground) {
  // A tilted plane: behind a hole there is only the floor pane (grey), no other part of the
  // surface. The 10 x 10 missing points remove the 11 x 11 cells around them, 14% of 29 x 29.
  const SurfaceData full = surface(30, 30, [](double x, double y) { return 1.0 + x + y; }, false);
  SurfaceData holed = full;
  for (int i = 10; i < 20; ++i)
    for (int j = 10; j < 20; ++j) holed.z(i, j) = kNaN;
  const QImage fullImage = renderSurface(full, kSize), holedImage = renderSurface(holed, kSize);
  const long fullPixels = meshPixels(fullImage).count, holedPixels = meshPixels(holedImage).count;
  EXPECT_LT(holedPixels, 0.92 * fullPixels);
  EXPECT_GT(holedPixels, 0.75 * fullPixels);
  // Where the mesh was, the hole shows grey pane (or grid line) pixels.
  long greyed = 0;
  for (int y = 0; y < kSize.height(); ++y)
    for (int x = 0; x < kSize.width(); ++x) {
      const QRgb before = fullImage.pixel(x, y), after = holedImage.pixel(x, y);
      const bool grey = qRed(after) == qGreen(after) && qGreen(after) == qBlue(after) && qRed(after) > 150;
      greyed += matchViridis(before).viridis && grey;
    }
  EXPECT_GT(greyed, 0.9 * (fullPixels - holedPixels));

  // Infinite values are holes too, also at a corner and along the border.
  SurfaceData ragged = bump();
  ragged.z(0, 0) = std::numeric_limits<double>::infinity();
  for (int j = 0; j < 30; j += 3) ragged.z(29, j) = -std::numeric_limits<double>::infinity();
  EXPECT_LT(meshPixels(renderSurface(ragged, kSize)).count, meshPixels(renderSurface(bump(), kSize)).count);
}

TEST(SurfaceRenderer, EdgeCasesRender) {
  // Constant z: no division by zero; the surface is viridis(0.5) throughout.
  const QImage flat = renderSurface(surface(10, 10, [](double, double) { return 3e-4; }), kSize);
  const MeshPixels f = meshPixels(flat);
  ASSERT_GT(f.count, 10000);
  EXPECT_NEAR(quantile(f.t, 0.5), 0.5, 0.03);
  EXPECT_NEAR(quantile(f.t, 0.1), quantile(f.t, 0.9), 0.03);

  // A 2 x 2 grid is one cell, purple in one corner and yellow in the other: the colour map is
  // applied per pixel, so the cell shows viridis throughout, not the brown of a purple-to-
  // yellow blend of vertex colours.
  SurfaceData tiny = surface(2, 2, [](double x, double y) { return 1.0 + x + 2.0 * y; }, false);
  const QImage tinyImage = renderSurface(tiny, kSize);
  const MeshPixels t = meshPixels(tinyImage);
  EXPECT_GT(t.count, 50000);
  EXPECT_LT(quantile(t.t, 0.02), 0.1);
  EXPECT_GT(quantile(t.t, 0.98), 0.9);
  long offMap = 0;
  const int barLeft = colourBar(tinyImage).left();
  for (int y = 0; y < kSize.height(); ++y)
    for (int x = 0; x < barLeft; ++x) {
      const QRgb p = tinyImage.pixel(x, y);
      const int chroma = std::max({qRed(p), qGreen(p), qBlue(p)}) - std::min({qRed(p), qGreen(p), qBlue(p)});
      offMap += chroma > 40 && !matchViridis(p).viridis;
    }
  EXPECT_LT(offMap, t.count / 100);  // anti-aliased edges only

  // Non-uniform spacing moves the vertices: a different picture of the same z values.
  SurfaceData uniform = bump(0.5, 0.5, 12);
  SurfaceData stretched = uniform;
  for (double& x : stretched.x) x = x * x;
  for (double& y : stretched.y) y = std::sqrt(y);
  EXPECT_GT(differingPixels(renderSurface(uniform, kSize), renderSurface(stretched, kSize)), 10000);

  // Linear z with negative values and tiny images work too.
  SurfaceData linear = surface(15, 15, [](double x, double y) { return std::sin(6 * x) * std::cos(4 * y) - 2.0; }, false);
  EXPECT_GT(meshPixels(renderSurface(linear, kSize)).count, 10000);
  EXPECT_EQ(renderSurface(linear, QSize(60, 40)).size(), QSize(60, 40));
}

void expectInvalid(const SurfaceData& d, QSize size, const std::string& fragment) {
  try {
    renderSurface(d, size);
    ADD_FAILURE() << "no exception; expected one mentioning \"" << fragment << "\"";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(SurfaceRenderer, InvalidInputThrows) {
  const SurfaceData good = bump(0.5, 0.5, 6);
  expectInvalid(good, QSize(0, 100), "is empty");
  expectInvalid(good, QSize(100, -1), "is empty");
  expectInvalid(good, QSize(), "is empty");
  expectInvalid(good, QSize(100, 9000), "exceeds 8192");

  SurfaceData d = good;
  d.z.resize(5, 6);
  expectInvalid(d, kSize, "z is 5 x 6 but y has 6 and x has 6");
  d = good;
  d.z.resize(6, 7);
  expectInvalid(d, kSize, "z must be y.size() x x.size()");

  SurfaceData one;
  one.x = {1.0};
  one.y = {1.0, 2.0};
  one.z = Eigen::MatrixXd::Ones(2, 1);
  expectInvalid(one, kSize, "x has 1 point(s); at least 2");
  one.x = {1.0, 2.0};
  one.y = {};
  one.z = Eigen::MatrixXd::Ones(0, 2);
  expectInvalid(one, kSize, "y has 0 point(s)");

  d = good;
  d.x[3] = d.x[2];
  expectInvalid(d, kSize, "x[3] = 0.4 is not greater than x[2] = 0.4");
  d = good;
  d.y = std::vector<double>(d.y.rbegin(), d.y.rend());
  expectInvalid(d, kSize, "y must be strictly increasing");
  d = good;
  d.y[0] = kNaN;
  expectInvalid(d, kSize, "y[0] = nan is not finite");

  d = good;
  d.z(2, 3) = -1.0;
  expectInvalid(d, kSize, "z(2, 3) = -1 is not positive, but logZ is set");
  d.logZ = false;
  EXPECT_NO_THROW(renderSurface(d, QSize(200, 120)));
  d.z(2, 3) = 0.0;
  d.logZ = true;
  expectInvalid(d, kSize, "z(2, 3) = 0 is not positive");

  d = good;
  d.z.setConstant(kNaN);
  expectInvalid(d, kSize, "no grid cell has four finite z values");
  SurfaceData checker = surface(3, 3, [](double, double) { return 1.0; });
  checker.z(1, 1) = kNaN;  // every cell touches the centre
  expectInvalid(checker, kSize, "no grid cell has four finite z values");
}

}  // namespace
}  // namespace koopinv::reports

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  ::testing::InitGoogleTest(&argc, argv);
  QApplication app(argc, argv);
  koopinv::reports::registerFonts();
  if (argc > 1 && std::string(argv[1]) == "--print-render-hash") {  // SamePixelsInAnotherProcess
    std::cout << koopinv::reports::pixelHash(koopinv::reports::hashReferenceImage()).toStdString() << std::endl;
    return 0;
  }
  return RUN_ALL_TESTS();
}
