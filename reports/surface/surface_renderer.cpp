// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/surface/surface_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <string>

#include <Eigen/Geometry>
#include <GL/osmesa.h>  // also declares the gl* prototypes: used only through decltype below

#include <QFontMetricsF>
#include <QGuiApplication>
#include <QPainter>
#include <QPen>
#include <QPointF>
#include <QRectF>
#include <QTransform>

#include "core/number_text.h"
#include "reports/style.h"

namespace koopinv::reports {
namespace {

// ---------------------------------------------------------------------------------------------
// GL through OSMesaGetProcAddress only (see the link-order note in the header). decltype(&::glX)
// names the type of the prototype without referring to the symbol.
#define KOOPINV_GL_FUNCTIONS(X)                                                                 \
  X(GetString) X(GetError) X(Viewport) X(ClearColor) X(Clear) X(Enable) X(Disable) X(Hint)     \
  X(MatrixMode) X(LoadIdentity) X(LoadMatrixd) X(Lightfv) X(LightModelfv) X(LightModeli)       \
  X(ColorMaterial) X(Materialfv) X(ShadeModel) X(DepthFunc) X(DepthMask) X(PolygonOffset)      \
  X(BlendFunc) X(LineWidth) X(Begin) X(End) X(Vertex3d) X(Normal3d) X(Color4d) X(Finish)        \
  X(GenTextures) X(BindTexture) X(DeleteTextures) X(TexImage1D) X(TexParameteri) X(TexEnvi)    \
  X(TexCoord1d) X(PixelStorei)

struct Gl {
#define KOOPINV_GL_MEMBER(name) decltype(&::gl##name) name = nullptr;
  KOOPINV_GL_FUNCTIONS(KOOPINV_GL_MEMBER)
#undef KOOPINV_GL_MEMBER
};

Gl loadGl() {
  Gl gl;
#define KOOPINV_GL_LOAD(name)                                                                   \
  gl.name = reinterpret_cast<decltype(gl.name)>(OSMesaGetProcAddress("gl" #name));             \
  if (!gl.name) throw RenderError("OSMesaGetProcAddress found no gl" #name);
  KOOPINV_GL_FUNCTIONS(KOOPINV_GL_LOAD)
#undef KOOPINV_GL_LOAD
  return gl;
}
#undef KOOPINV_GL_FUNCTIONS

// ---------------------------------------------------------------------------------------------
// Fixed camera and box.
constexpr double kPi = 3.14159265358979323846;
constexpr double kAzimuthDeg = -60.0;
constexpr double kElevationDeg = 28.0;
constexpr double kBoxHalfHeight = 0.75;  ///< box is [-1, 1] x [-1, 1] x [-h, h]
constexpr int kSupersample = 2;          ///< GL renders at this multiple of the requested size
constexpr double kAmbient = 0.4;
constexpr double kDiffuse = 0.6;
const QColor kBackground(255, 255, 255);
const QColor kPane(243, 243, 243);
const QColor kPaneEdge(175, 175, 175);

std::string sizeText(QSize size) {
  return std::to_string(size.width()) + " x " + std::to_string(size.height());
}

// ---------------------------------------------------------------------------------------------
// Validation of the caller's data.
void checkAxis(const std::vector<double>& v, const char* name) {
  if (v.size() < 2)
    throw std::invalid_argument(std::string("renderSurface: ") + name + " has " + std::to_string(v.size()) +
                                " point(s); at least 2 are needed");
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]))
      throw std::invalid_argument(std::string("renderSurface: ") + name + "[" + std::to_string(i) + "] = " +
                                  numberText(v[i]) + " is not finite");
    if (i > 0 && !(v[i] > v[i - 1]))
      throw std::invalid_argument(std::string("renderSurface: ") + name + "[" + std::to_string(i) + "] = " +
                                  numberText(v[i]) + " is not greater than " + name + "[" + std::to_string(i - 1) +
                                  "] = " + numberText(v[i - 1]) + ": " + name + " must be strictly increasing");
  }
}

void validate(const SurfaceData& d, QSize size) {
  if (size.width() <= 0 || size.height() <= 0)
    throw std::invalid_argument("renderSurface: the image size " + sizeText(size) + " is empty");
  if (size.width() > kMaxSurfaceImageSide || size.height() > kMaxSurfaceImageSide)
    throw std::invalid_argument("renderSurface: the image size " + sizeText(size) + " exceeds " +
                                std::to_string(kMaxSurfaceImageSide) + " pixels per side");
  checkAxis(d.x, "x");
  checkAxis(d.y, "y");
  if (d.z.rows() != static_cast<Eigen::Index>(d.y.size()) || d.z.cols() != static_cast<Eigen::Index>(d.x.size()))
    throw std::invalid_argument("renderSurface: z is " + std::to_string(d.z.rows()) + " x " + std::to_string(d.z.cols()) +
                                " but y has " + std::to_string(d.y.size()) + " and x has " + std::to_string(d.x.size()) +
                                " points: z must be y.size() x x.size() (one row per y, one column per x)");
  if (d.logZ) {
    for (Eigen::Index i = 0; i < d.z.rows(); ++i)
      for (Eigen::Index j = 0; j < d.z.cols(); ++j)
        if (std::isfinite(d.z(i, j)) && d.z(i, j) <= 0.0)
          throw std::invalid_argument("renderSurface: z(" + std::to_string(i) + ", " + std::to_string(j) + ") = " +
                                      numberText(d.z(i, j)) +
                                      " is not positive, but logZ is set (mark a missing point with NaN)");
  }
  bool anyCell = false;
  for (Eigen::Index i = 0; i + 1 < d.z.rows() && !anyCell; ++i)
    for (Eigen::Index j = 0; j + 1 < d.z.cols() && !anyCell; ++j)
      anyCell = std::isfinite(d.z(i, j)) && std::isfinite(d.z(i + 1, j)) && std::isfinite(d.z(i, j + 1)) &&
                std::isfinite(d.z(i + 1, j + 1));
  if (!anyCell)
    throw std::invalid_argument("renderSurface: no grid cell has four finite z values: there is no surface to draw");
}

// ---------------------------------------------------------------------------------------------
// Ticks. A tick's value is in display units: log10(z) for a log z axis.
struct Tick {
  double value;
  QString label;
};

double niceStep(double range, int target) {
  const double raw = range / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  const double nice = f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0;
  return nice * magnitude;
}

QString numberLabel(double v, double step) {
  if (std::abs(v) < step * 1e-6) v = 0.0;  // no "-0" and no 1e-17 for zero
  if (std::max(std::abs(v), step) >= 1e5 || step < 1e-4) return QString::number(v, 'g', 4);
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return QString::number(v, 'f', decimals);
}

std::vector<Tick> linearTicks(double lo, double hi, int target) {
  const double step = niceStep(hi - lo, target);
  std::vector<Tick> ticks;
  const double k0 = std::ceil(lo / step - 1e-9), k1 = std::floor(hi / step + 1e-9);
  for (double k = k0; k <= k1; k += 1.0) {
    const double v = std::clamp(k * step, lo, hi);
    ticks.push_back({v, numberLabel(k * step, step)});
  }
  return ticks;
}

QString powerLabel(int mantissa, int exponent) {
  if (exponent == 0) return QString::number(mantissa);
  return QStringLiteral("%1e%2").arg(mantissa).arg(exponent);
}

/// Ticks of a log axis over [lo, hi] in log10 units: at decades (every 2nd, 3rd, 5th, ...
/// decade when there are many), or when fewer than 3 decades lie in the range at 1 and 3, 1, 2
/// and 5, or 1 to 9 times a decade, and plain numbers as the last resort.
std::vector<Tick> logTicks(double lo, double hi) {
  const double eps = 1e-9;
  const int d0 = static_cast<int>(std::ceil(lo - eps)), d1 = static_cast<int>(std::floor(hi + eps));
  std::vector<Tick> ticks;
  if (d1 - d0 + 1 >= 3) {
    int stride = 1;
    for (const int s : {1, 2, 3, 5, 10, 20, 25, 50, 100}) {
      stride = s;
      if ((d1 - d0) / s + 1 <= 7) break;
    }
    for (int d = d0; d <= d1; ++d)
      if (d % stride == 0) ticks.push_back({std::clamp(static_cast<double>(d), lo, hi), powerLabel(1, d)});
    return ticks;
  }
  for (const std::vector<int>& mantissas :
       {std::vector<int>{1, 3}, std::vector<int>{1, 2, 5}, std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9}}) {
    ticks.clear();
    for (int e = static_cast<int>(std::floor(lo)) - 1; e <= static_cast<int>(std::ceil(hi)); ++e)
      for (const int m : mantissas) {
        const double v = std::log10(static_cast<double>(m)) + e;
        if (v >= lo - eps && v <= hi + eps) ticks.push_back({std::clamp(v, lo, hi), powerLabel(m, e)});
      }
    if (ticks.size() >= 3) return ticks;
  }
  if (ticks.size() >= 2) return ticks;
  ticks.clear();
  for (const Tick& t : linearTicks(std::pow(10.0, lo), std::pow(10.0, hi), 4))
    ticks.push_back({std::clamp(std::log10(t.value), lo, hi), t.label});
  return ticks;
}

// ---------------------------------------------------------------------------------------------
// The surface in box coordinates.
struct Mesh {
  int nx = 0, ny = 0;
  double zLo = 0.0, zHi = 1.0;           ///< display range (log10 units with logZ)
  std::vector<Eigen::Vector3d> p;        ///< ny * nx positions, row-major (i = y, j = x)
  std::vector<Eigen::Vector3d> n;        ///< unit normals
  std::vector<double> t;                 ///< normalised display value in [0, 1], the colour map's argument
  std::vector<char> finite;
  std::vector<char> cell;                ///< (ny-1) * (nx-1): drawn
  /// x or y (with its grid coordinates) to the box's [-1, 1].
  static double boxXY(double v, const std::vector<double>& grid) { return -1.0 + 2.0 * (v - grid.front()) / (grid.back() - grid.front()); }
  double boxZ(double v) const { return -kBoxHalfHeight + 2.0 * kBoxHalfHeight * (v - zLo) / (zHi - zLo); }
  int at(int i, int j) const { return i * nx + j; }
  bool cellDrawn(int i, int j) const { return i >= 0 && j >= 0 && i < ny - 1 && j < nx - 1 && cell[i * (nx - 1) + j]; }
};

Mesh buildMesh(const SurfaceData& d) {
  Mesh m;
  m.nx = static_cast<int>(d.x.size());
  m.ny = static_cast<int>(d.y.size());
  const std::size_t count = static_cast<std::size_t>(m.nx) * m.ny;
  std::vector<double> v(count);
  double lo = INFINITY, hi = -INFINITY;
  m.finite.assign(count, 0);
  for (int i = 0; i < m.ny; ++i)
    for (int j = 0; j < m.nx; ++j) {
      const double z = d.z(i, j);
      const double value = !std::isfinite(z) ? NAN : d.logZ ? std::log10(z) : z;
      v[m.at(i, j)] = value;
      if (std::isfinite(value)) {
        m.finite[m.at(i, j)] = 1;
        lo = std::min(lo, value);
        hi = std::max(hi, value);
      }
    }
  if (!(hi - lo > 1e-9 * std::max({1.0, std::abs(lo), std::abs(hi)}))) {  // constant z
    const double pad = d.logZ ? 0.5 : (lo != 0.0 ? 0.5 * std::abs(lo) : 1.0);
    lo -= pad;
    hi += pad;
  }
  m.zLo = lo;
  m.zHi = hi;

  m.p.assign(count, Eigen::Vector3d::Zero());
  m.t.assign(count, 0.0);
  for (int i = 0; i < m.ny; ++i)
    for (int j = 0; j < m.nx; ++j) {
      const int k = m.at(i, j);
      if (!m.finite[k]) continue;
      m.p[k] = Eigen::Vector3d(m.boxXY(d.x[j], d.x), m.boxXY(d.y[i], d.y), m.boxZ(v[k]));
      m.t[k] = std::clamp((v[k] - lo) / (hi - lo), 0.0, 1.0);
    }
  m.cell.assign(static_cast<std::size_t>(m.nx - 1) * (m.ny - 1), 0);
  for (int i = 0; i + 1 < m.ny; ++i)
    for (int j = 0; j + 1 < m.nx; ++j)
      m.cell[i * (m.nx - 1) + j] = m.finite[m.at(i, j)] && m.finite[m.at(i + 1, j)] && m.finite[m.at(i, j + 1)] &&
                                   m.finite[m.at(i + 1, j + 1)];
  // Normals from central differences (one-sided at the border and next to holes).
  m.n.assign(count, Eigen::Vector3d::UnitZ());
  const auto difference = [&](int i0, int j0, int i1, int j1, int i2, int j2, const Eigen::Vector3d& fallback) {
    const bool before = i1 >= 0 && j1 >= 0 && m.finite[m.at(i1, j1)];
    const bool after = i2 < m.ny && j2 < m.nx && m.finite[m.at(i2, j2)];
    if (before && after) return Eigen::Vector3d(m.p[m.at(i2, j2)] - m.p[m.at(i1, j1)]);
    if (after) return Eigen::Vector3d(m.p[m.at(i2, j2)] - m.p[m.at(i0, j0)]);
    if (before) return Eigen::Vector3d(m.p[m.at(i0, j0)] - m.p[m.at(i1, j1)]);
    return fallback;
  };
  for (int i = 0; i < m.ny; ++i)
    for (int j = 0; j < m.nx; ++j) {
      if (!m.finite[m.at(i, j)]) continue;
      const Eigen::Vector3d tx = difference(i, j, i, j - 1, i, j + 1, Eigen::Vector3d::UnitX());
      const Eigen::Vector3d ty = difference(i, j, i - 1, j, i + 1, j, Eigen::Vector3d::UnitY());
      const Eigen::Vector3d normal = tx.cross(ty);
      if (normal.norm() > 0.0) m.n[m.at(i, j)] = normal.normalized();
    }
  return m;
}

// ---------------------------------------------------------------------------------------------
// Camera: modelview = the view rotation; projection = orthographic, mapping the view plane to
// image pixels px = cx + S u, py = cy - S v (y down) for the final image size W x H. The same
// matrices go to GL and project the label anchors.
struct Camera {
  Eigen::Vector3d right, up, toViewer;
  double scale = 1.0, cx = 0.0, cy = 0.0;  ///< S and the image position of the box centre
  double width = 1.0, height = 1.0;

  Camera() {
    const double a = kAzimuthDeg * kPi / 180.0, e = kElevationDeg * kPi / 180.0;
    toViewer = Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    right = Eigen::Vector3d::UnitZ().cross(toViewer).normalized();
    up = toViewer.cross(right);
  }
  QPointF pixel(const Eigen::Vector3d& p) const { return {cx + scale * right.dot(p), cy - scale * up.dot(p)}; }
  QPointF direction(const Eigen::Vector3d& d) const {  ///< unit screen direction of a 3D direction
    const QPointF v(right.dot(d), -up.dot(d));
    const double length = std::hypot(v.x(), v.y());
    return length > 0.0 ? v / length : QPointF(0.0, 1.0);
  }
  double pixelLength(const Eigen::Vector3d& d) const { return scale * std::hypot(right.dot(d), up.dot(d)); }
  Eigen::Matrix4d modelview() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<1, 3>(0, 0) = right.transpose();
    m.block<1, 3>(1, 0) = up.transpose();
    m.block<1, 3>(2, 0) = toViewer.transpose();
    return m;
  }
  Eigen::Matrix4d projection() const {
    const double depth = 1.05 * std::sqrt(2.0 + kBoxHalfHeight * kBoxHalfHeight);
    Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
    p(0, 0) = 2.0 * scale / width;
    p(0, 3) = 2.0 * cx / width - 1.0;
    p(1, 1) = 2.0 * scale / height;
    p(1, 3) = 1.0 - 2.0 * cy / height;
    p(2, 2) = -1.0 / depth;  // glOrtho(near = -depth, far = depth)
    p(3, 3) = 1.0;
    return p;
  }
};

std::array<Eigen::Vector3d, 8> boxCorners() {
  std::array<Eigen::Vector3d, 8> c;
  for (int k = 0; k < 8; ++k)
    c[k] = Eigen::Vector3d(k & 1 ? 1.0 : -1.0, k & 2 ? 1.0 : -1.0, k & 4 ? kBoxHalfHeight : -kBoxHalfHeight);
  return c;
}

// ---------------------------------------------------------------------------------------------
// Layout: sizes in final image pixels.
struct Metrics {
  double scale;  ///< image size over the style's logical figure size
  QFont title, label, tick;
  double pad, tickLength, labelGap, axisLine, thinLine, wireLine;
};

/// The style's font at `points` scaled with the image, and never below 8 pixels (legible).
QFont pixelFont(double points, double scale, bool bold = false) {
  QFont f = styleFont(points, bold);
  f.setPixelSize(std::max(8, static_cast<int>(std::lround(points * 96.0 / 72.0 * scale))));
  return f;
}

Metrics metricsFor(QSize size) {
  const Style& s = style();
  Metrics m;
  m.scale = std::max(0.5, std::min(double(size.width()) / s.logicalSize.width(),
                                   double(size.height()) / s.logicalSize.height()));
  m.title = pixelFont(s.titleSize, m.scale, true);
  m.label = pixelFont(s.labelSize, m.scale);
  m.tick = pixelFont(s.tickSize, m.scale);
  m.pad = 10.0 * m.scale;
  m.tickLength = 4.0 * m.scale;
  m.labelGap = 3.0 * m.scale;
  m.axisLine = s.thinLine * 1.25 * m.scale;
  m.thinLine = s.thinLine * m.scale;
  m.wireLine = 0.6 * m.scale;
  return m;
}

struct TextItem {
  QString text;
  QFont font;
  QColor colour;
  QPointF centre;
  double angleDeg = 0.0;
  QSizeF size;
  QRectF bounds() const {  ///< axis-aligned bounds of the rotated text box
    const double a = angleDeg * kPi / 180.0;
    const double hx = 0.5 * (std::abs(std::cos(a)) * size.width() + std::abs(std::sin(a)) * size.height());
    const double hy = 0.5 * (std::abs(std::sin(a)) * size.width() + std::abs(std::cos(a)) * size.height());
    return {centre.x() - hx, centre.y() - hy, 2.0 * hx, 2.0 * hy};
  }
  double halfExtent(QPointF u) const {  ///< half of the text box's extent along the unit vector u
    const double a = angleDeg * kPi / 180.0;
    return 0.5 * (std::abs(u.x() * std::cos(a) + u.y() * std::sin(a)) * size.width() +
                  std::abs(-u.x() * std::sin(a) + u.y() * std::cos(a)) * size.height());
  }
};

TextItem textItem(const QString& text, const QFont& font, const QColor& colour, double angleDeg = 0.0) {
  const QFontMetricsF fm(font);
  return {text, font, colour, QPointF(), angleDeg, QSizeF(fm.horizontalAdvance(text), fm.height())};
}

/// Angle of a screen direction, turned so that text along it reads left to right (or upwards).
double readableAngle(QPointF d) {
  double a = std::atan2(d.y(), d.x()) * 180.0 / kPi;
  if (a >= 89.5) a -= 180.0;
  if (a < -90.5) a += 180.0;
  return a;
}

double dot(QPointF a, QPointF b) { return a.x() * b.x() + a.y() * b.y(); }

/// One axis of the box: an edge, the outward direction of its tick labels, and its ticks.
struct Axis {
  Eigen::Vector3d from, to;  ///< the edge, box coordinates
  Eigen::Vector3d outward;   ///< unit, 3D direction of the tick marks and labels
  int coordinate;            ///< 0 x, 1 y, 2 z
  std::vector<Tick> ticks;
  std::vector<double> boxPositions;  ///< the ticks along the edge's coordinate
  QString title;
  Eigen::Vector3d point(double boxValue) const {
    Eigen::Vector3d p = from;
    p[coordinate] = boxValue;
    return p;
  }
};

struct Layout {
  Camera camera;
  Metrics metrics;
  std::array<Axis, 3> axes;
  std::array<int, 3> backSide;  ///< per coordinate: -1 or +1, the side of the back pane
  std::vector<TextItem> texts;
  QRect colourBar;
  std::vector<Tick> zTicks;
};

/// Tick labels and axis titles for the camera's current scale and position. A tick label that
/// would overlap one already placed is left out (its tick mark stays).
std::vector<TextItem> axisTexts(const Layout& layout) {
  const Camera& cam = layout.camera;
  const Metrics& m = layout.metrics;
  std::vector<TextItem> texts;
  std::vector<QRectF> placed;
  for (const Axis& axis : layout.axes) {
    const QPointF u = cam.direction(axis.outward);
    const QPointF a0 = cam.pixel(axis.from), a1 = cam.pixel(axis.to);
    QPointF along = a1 - a0;
    along /= std::max(1e-12, std::hypot(along.x(), along.y()));
    QPointF normal(-along.y(), along.x());
    if (dot(normal, u) < 0.0) normal = -normal;
    double far = m.tickLength;  // how far the tick labels reach from the axis line, along normal
    for (std::size_t k = 0; k < axis.ticks.size(); ++k) {
      const QPointF anchor = cam.pixel(axis.point(axis.boxPositions[k]));
      TextItem t = textItem(axis.ticks[k].label, m.tick, style().axis);
      t.centre = anchor + u * (m.tickLength + m.labelGap + t.halfExtent(u));
      const QRectF r = t.bounds();
      if (std::any_of(placed.begin(), placed.end(), [&](const QRectF& q) { return q.intersects(r); })) continue;
      placed.push_back(r.adjusted(-m.labelGap, -m.labelGap, m.labelGap, m.labelGap));
      far = std::max(far, dot(t.centre - a0, normal) + t.halfExtent(normal));
      texts.push_back(t);
    }
    if (!axis.title.isEmpty()) {
      TextItem t = textItem(axis.title, m.label, QColor(0, 0, 0), readableAngle(along));
      t.centre = 0.5 * (a0 + a1) + normal * (far + 2.0 * m.labelGap + t.halfExtent(normal));
      placed.push_back(t.bounds());
      texts.push_back(t);
    }
  }
  return texts;
}

QRectF unite(QRectF r, const std::vector<TextItem>& texts) {
  for (const TextItem& t : texts) r = r.united(t.bounds());
  return r;
}

Layout layoutFor(const SurfaceData& data, const Mesh& mesh, QSize size) {
  Layout L;
  L.metrics = metricsFor(size);
  const Metrics& m = L.metrics;
  Camera& cam = L.camera;
  cam.width = size.width();
  cam.height = size.height();

  // Back panes face away from the viewer; the axes run along the front floor edges, z along the
  // leftmost vertical edge.
  for (int c = 0; c < 3; ++c) L.backSide[c] = cam.toViewer[c] > 0.0 ? -1 : 1;
  const double zFloor = -kBoxHalfHeight;
  const double yFront = -L.backSide[1], xFront = -L.backSide[0];
  const double xs[2] = {-1.0, 1.0};
  double bestLeft = INFINITY, zx = -1.0, zy = -1.0;
  for (const double x : xs)
    for (const double y : xs) {
      const double u = cam.right.dot(Eigen::Vector3d(x, y, 0.0));
      if (u < bestLeft) bestLeft = u, zx = x, zy = y;
    }
  Axis& ax = L.axes[0];
  ax = {Eigen::Vector3d(-1.0, yFront, zFloor), Eigen::Vector3d(1.0, yFront, zFloor), Eigen::Vector3d(0.0, yFront, 0.0), 0, {}, {}, data.xLabel};
  Axis& ay = L.axes[1];
  ay = {Eigen::Vector3d(xFront, -1.0, zFloor), Eigen::Vector3d(xFront, 1.0, zFloor), Eigen::Vector3d(xFront, 0.0, 0.0), 1, {}, {}, data.yLabel};
  Axis& az = L.axes[2];
  az = {Eigen::Vector3d(zx, zy, -kBoxHalfHeight), Eigen::Vector3d(zx, zy, kBoxHalfHeight),
        Eigen::Vector3d(zx, zy, 0.0).normalized(), 2, {}, {}, data.zLabel};

  ax.ticks = linearTicks(data.x.front(), data.x.back(), 5);
  for (const Tick& t : ax.ticks) ax.boxPositions.push_back(mesh.boxXY(t.value, data.x));
  ay.ticks = linearTicks(data.y.front(), data.y.back(), 5);
  for (const Tick& t : ay.ticks) ay.boxPositions.push_back(mesh.boxXY(t.value, data.y));
  az.ticks = data.logZ ? logTicks(mesh.zLo, mesh.zHi) : linearTicks(mesh.zLo, mesh.zHi, 5);
  for (const Tick& t : az.ticks) az.boxPositions.push_back(mesh.boxZ(t.value));
  L.zTicks = az.ticks;

  // Title block on top, colour bar block on the right, the box with its labels in between.
  const double W = size.width(), H = size.height();
  const QFontMetricsF titleFm(m.title), labelFm(m.label), tickFm(m.tick);
  const double titleBlock = data.title.isEmpty() ? 0.0 : titleFm.height() + 0.5 * m.pad;
  double tickWidth = 0.0;
  for (const Tick& t : L.zTicks) tickWidth = std::max(tickWidth, tickFm.horizontalAdvance(t.label));
  const double barWidth = 14.0 * m.scale;
  const double barBlock = barWidth + m.tickLength + m.labelGap + tickWidth +
                          (data.zLabel.isEmpty() ? 0.0 : 2.0 * m.labelGap + labelFm.height());
  const QRectF area(m.pad, m.pad + titleBlock, std::max(1.0, W - 4.0 * m.pad - barBlock),
                    std::max(1.0, H - 2.0 * m.pad - titleBlock));

  double uMin = INFINITY, uMax = -INFINITY, vMin = INFINITY, vMax = -INFINITY;
  for (const Eigen::Vector3d& c : boxCorners()) {
    uMin = std::min(uMin, cam.right.dot(c)), uMax = std::max(uMax, cam.right.dot(c));
    vMin = std::min(vMin, cam.up.dot(c)), vMax = std::max(vMax, cam.up.dot(c));
  }
  const double du = uMax - uMin, dv = vMax - vMin;
  const double minScale = 0.15 * std::min(W / du, H / dv);
  const auto boxRect = [&] { return QRectF(cam.scale * uMin, -cam.scale * vMax, cam.scale * du, cam.scale * dv); };
  cam.cx = cam.cy = 0.0;
  cam.scale = std::max(minScale, 0.8 * std::min(area.width() / du, area.height() / dv));
  for (int iteration = 0; iteration < 6; ++iteration) {
    const QRectF box = boxRect();
    const QRectF all = unite(box, axisTexts(L));
    const double left = box.left() - all.left(), rightOver = all.right() - box.right();
    const double top = box.top() - all.top(), bottom = all.bottom() - box.bottom();
    cam.scale = std::max(minScale, std::min((area.width() - left - rightOver) / du, (area.height() - top - bottom) / dv));
  }
  for (int iteration = 0; iteration < 20; ++iteration) {  // labels move a little with the scale
    const QRectF all = unite(boxRect(), axisTexts(L));
    if ((all.width() <= area.width() && all.height() <= area.height()) || cam.scale <= minScale) break;
    cam.scale = std::max(minScale, cam.scale * 0.98);
  }
  // The box with its labels and the colour bar block, as one group centred horizontally.
  const QRectF all = unite(boxRect(), axisTexts(L));
  const double groupLeft = area.left() + 0.5 * std::max(0.0, area.width() - all.width());
  cam.cx = groupLeft - all.left();
  cam.cy = area.center().y() - all.center().y();
  L.texts = axisTexts(L);

  if (!data.title.isEmpty()) {
    TextItem t = textItem(data.title, m.title, QColor(0, 0, 0));
    t.centre = QPointF(0.5 * W, m.pad + 0.5 * titleFm.height());
    L.texts.push_back(t);
  }
  const int barLeft = static_cast<int>(std::lround(groupLeft + all.width() + 2.0 * m.pad));
  const int barHeight = static_cast<int>(std::lround(0.72 * area.height()));
  const int barTop = static_cast<int>(std::lround(area.center().y() - 0.5 * barHeight));
  L.colourBar = QRect(barLeft, barTop, std::max(1, static_cast<int>(std::lround(barWidth))), std::max(1, barHeight));
  return L;
}

// ---------------------------------------------------------------------------------------------
// GL.
struct OsmesaContext {
  OSMesaContext context = nullptr;
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;
  OsmesaContext() {
    const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                              OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
    context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context) throw RenderError("OSMesaCreateContextAttribs failed: OSMesa cannot make an RGBA context with a depth buffer");
  }
  ~OsmesaContext() {
    OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(context);
  }
};

void colour(const Gl& gl, const QColor& c, double alpha = 1.0) { gl.Color4d(c.redF(), c.greenF(), c.blueF(), alpha); }
void vertex(const Gl& gl, const Eigen::Vector3d& p) { gl.Vertex3d(p.x(), p.y(), p.z()); }
void line(const Gl& gl, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  vertex(gl, a);
  vertex(gl, b);
}

/// The back panes with grid lines and edges, drawn behind everything (no depth writes).
void drawPanes(const Gl& gl, const Layout& L, double px) {
  const double h = kBoxHalfHeight;
  const std::array<double, 3> lo{-1.0, -1.0, -h}, hi{1.0, 1.0, h};
  gl.DepthMask(GL_FALSE);
  for (int c = 0; c < 3; ++c) {
    const int a = (c + 1) % 3, b = (c + 2) % 3;  // the pane's in-plane coordinates
    const double fixed = L.backSide[c] < 0 ? lo[c] : hi[c];
    const auto corner = [&](double va, double vb) {
      Eigen::Vector3d p;
      p[c] = fixed, p[a] = va, p[b] = vb;
      return p;
    };
    colour(gl, kPane);
    gl.Begin(GL_QUADS);
    vertex(gl, corner(lo[a], lo[b]));
    vertex(gl, corner(hi[a], lo[b]));
    vertex(gl, corner(hi[a], hi[b]));
    vertex(gl, corner(lo[a], hi[b]));
    gl.End();
    gl.LineWidth(static_cast<float>(L.metrics.thinLine * px));
    colour(gl, style().grid);
    gl.Begin(GL_LINES);
    for (const int along : {a, b}) {
      const int other = along == a ? b : a;
      for (const double t : L.axes[along].boxPositions) {
        Eigen::Vector3d p0 = corner(lo[a], lo[b]), p1 = corner(lo[a], lo[b]);
        p0[along] = p1[along] = t;
        p0[other] = lo[other];
        p1[other] = hi[other];
        line(gl, p0, p1);
      }
    }
    gl.End();
    colour(gl, kPaneEdge);
    gl.Begin(GL_LINE_LOOP);
    vertex(gl, corner(lo[a], lo[b]));
    vertex(gl, corner(hi[a], lo[b]));
    vertex(gl, corner(hi[a], hi[b]));
    vertex(gl, corner(lo[a], hi[b]));
    gl.End();
  }
  gl.DepthMask(GL_TRUE);
}

/// The colour map is a 1D texture, looked up per pixel: interpolating viridis colours between
/// vertices would leave the colour map on coarse grids (purple to yellow through brown).
constexpr int kColourMapTexels = 256;

void drawMesh(const Gl& gl, const Mesh& mesh, const Layout& L, double px) {
  std::vector<std::uint8_t> texels(4 * kColourMapTexels);
  for (int k = 0; k < kColourMapTexels; ++k) {
    const QColor c = viridis(double(k) / (kColourMapTexels - 1));
    texels[4 * k] = static_cast<std::uint8_t>(c.red());
    texels[4 * k + 1] = static_cast<std::uint8_t>(c.green());
    texels[4 * k + 2] = static_cast<std::uint8_t>(c.blue());
    texels[4 * k + 3] = 255;
  }
  GLuint texture = 0;
  gl.GenTextures(1, &texture);
  gl.BindTexture(GL_TEXTURE_1D, texture);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexImage1D(GL_TEXTURE_1D, 0, GL_RGBA8, kColourMapTexels, 0, GL_RGBA, GL_UNSIGNED_BYTE, texels.data());
  gl.TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);  // texel times the light
  gl.Enable(GL_TEXTURE_1D);

  gl.Enable(GL_LIGHTING);
  gl.Enable(GL_COLOR_MATERIAL);
  gl.Enable(GL_NORMALIZE);
  gl.Enable(GL_POLYGON_OFFSET_FILL);
  gl.PolygonOffset(1.0f, 1.0f);
  gl.Color4d(1.0, 1.0, 1.0, 1.0);  // white material: the light factor alone
  gl.Begin(GL_TRIANGLES);
  const auto put = [&](int k) {
    gl.Normal3d(mesh.n[k].x(), mesh.n[k].y(), mesh.n[k].z());
    gl.TexCoord1d((0.5 + mesh.t[k] * (kColourMapTexels - 1)) / kColourMapTexels);  // texel centres
    vertex(gl, mesh.p[k]);
  };
  for (int i = 0; i + 1 < mesh.ny; ++i)
    for (int j = 0; j + 1 < mesh.nx; ++j) {
      if (!mesh.cellDrawn(i, j)) continue;
      const int k00 = mesh.at(i, j), k01 = mesh.at(i, j + 1), k10 = mesh.at(i + 1, j), k11 = mesh.at(i + 1, j + 1);
      put(k00), put(k01), put(k11);
      put(k00), put(k11), put(k10);
    }
  gl.End();
  gl.Disable(GL_POLYGON_OFFSET_FILL);
  gl.Disable(GL_LIGHTING);
  gl.Disable(GL_COLOR_MATERIAL);
  gl.Disable(GL_TEXTURE_1D);
  gl.DeleteTextures(1, &texture);

  // Thin grid lines on the surface (every stride-th grid line of a dense grid), translucent.
  const int stride = std::max(1, (std::max(mesh.nx, mesh.ny) + 44) / 45);
  gl.Enable(GL_BLEND);
  gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl.DepthMask(GL_FALSE);
  gl.LineWidth(static_cast<float>(L.metrics.wireLine * px));
  gl.Color4d(0.0, 0.0, 0.0, 0.28);
  gl.Begin(GL_LINES);
  for (int i = 0; i < mesh.ny; ++i)
    for (int j = 0; j < mesh.nx; ++j) {
      // The edge to the right belongs to the cells above and below it; draw it if one is drawn.
      if (j + 1 < mesh.nx && (i % stride == 0 || i == mesh.ny - 1) && (mesh.cellDrawn(i - 1, j) || mesh.cellDrawn(i, j)))
        line(gl, mesh.p[mesh.at(i, j)], mesh.p[mesh.at(i, j + 1)]);
      if (i + 1 < mesh.ny && (j % stride == 0 || j == mesh.nx - 1) && (mesh.cellDrawn(i, j - 1) || mesh.cellDrawn(i, j)))
        line(gl, mesh.p[mesh.at(i, j)], mesh.p[mesh.at(i + 1, j)]);
    }
  gl.End();
  gl.DepthMask(GL_TRUE);
  gl.Disable(GL_BLEND);
}

/// The three axes with tick marks, on top of everything (they lie on the box's silhouette).
void drawAxes(const Gl& gl, const Layout& L, double px) {
  gl.Disable(GL_DEPTH_TEST);
  colour(gl, style().axis);
  gl.LineWidth(static_cast<float>(L.metrics.axisLine * px));
  gl.Begin(GL_LINES);
  for (const Axis& axis : L.axes) {
    line(gl, axis.from, axis.to);
    const double length = L.metrics.tickLength / L.camera.pixelLength(axis.outward);
    for (const double t : axis.boxPositions) line(gl, axis.point(t), axis.point(t) + length * axis.outward);
  }
  gl.End();
  gl.Enable(GL_DEPTH_TEST);
}

/// Renders the geometry at kSupersample times `size` and returns it box-filtered to `size`.
QImage renderGeometry(const Mesh& mesh, const Layout& L, QSize size) {
  static std::mutex osmesaMutex;
  const std::lock_guard<std::mutex> lock(osmesaMutex);

  const int s = kSupersample;
  const int wGl = s * size.width(), hGl = s * size.height();
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(wGl) * hGl * 4);
  const OsmesaContext context;  // after the buffer: released before it
  if (!OSMesaMakeCurrent(context.context, buffer.data(), GL_UNSIGNED_BYTE, wGl, hGl))
    throw RenderError("OSMesaMakeCurrent failed for a " + std::to_string(wGl) + " x " + std::to_string(hGl) + " buffer");
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer is the top of the image
  const Gl gl = loadGl();
  if (!gl.GetString(GL_VERSION))
    throw RenderError("glGetString(GL_VERSION) is null after OSMesaMakeCurrent: GL calls do not reach OSMesa");

  gl.Viewport(0, 0, wGl, hGl);
  gl.ClearColor(static_cast<float>(kBackground.redF()), static_cast<float>(kBackground.greenF()),
                static_cast<float>(kBackground.blueF()), 1.0f);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LEQUAL);
  gl.ShadeModel(GL_SMOOTH);

  gl.MatrixMode(GL_PROJECTION);
  const Eigen::Matrix4d projection = L.camera.projection();  // column-major, as GL wants
  gl.LoadMatrixd(projection.data());
  gl.MatrixMode(GL_MODELVIEW);
  gl.LoadIdentity();
  // One directional light from just above the viewer (eye coordinates, nearly a headlight), lighting
  // both sides: every face the viewer sees is lit, also the underside that a steep surface
  // shows below its front edge, and slopes are told apart by their shading.
  const Eigen::Vector3d light = Eigen::Vector3d(0.05, 0.2, 0.98).normalized();
  const GLfloat position[] = {static_cast<float>(light.x()), static_cast<float>(light.y()), static_cast<float>(light.z()), 0.0f};
  const GLfloat ambient[] = {float(kAmbient), float(kAmbient), float(kAmbient), 1.0f};
  const GLfloat diffuse[] = {float(kDiffuse), float(kDiffuse), float(kDiffuse), 1.0f};
  const GLfloat none[] = {0.0f, 0.0f, 0.0f, 1.0f};
  gl.Lightfv(GL_LIGHT0, GL_POSITION, position);
  gl.Lightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  gl.Lightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  gl.Lightfv(GL_LIGHT0, GL_SPECULAR, none);
  gl.LightModelfv(GL_LIGHT_MODEL_AMBIENT, none);
  gl.LightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  gl.Materialfv(GL_FRONT_AND_BACK, GL_SPECULAR, none);
  gl.ColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  gl.Enable(GL_LIGHT0);
  const Eigen::Matrix4d modelview = L.camera.modelview();
  gl.LoadMatrixd(modelview.data());

  drawPanes(gl, L, s);
  drawMesh(gl, mesh, L, s);
  drawAxes(gl, L, s);
  gl.Finish();

  std::string errors;
  for (int count = 0; count < 16; ++count) {  // GL keeps a bounded set of error flags
    const GLenum e = gl.GetError();
    if (e == GL_NO_ERROR) break;
    errors += (errors.empty() ? "0x" : ", 0x") + QString::number(e, 16).toStdString();
  }
  if (!errors.empty()) throw RenderError("GL reported error(s) " + errors + " while drawing the surface");

  // The renderer really drew: coloured (viridis, not grey) pixels where the mesh projects.
  double left = INFINITY, rightEdge = -INFINITY, top = INFINITY, bottom = -INFINITY;
  for (std::size_t k = 0; k < mesh.p.size(); ++k) {
    if (!mesh.finite[k]) continue;
    const QPointF q = L.camera.pixel(mesh.p[k]);
    left = std::min(left, q.x()), rightEdge = std::max(rightEdge, q.x());
    top = std::min(top, q.y()), bottom = std::max(bottom, q.y());
  }
  const int x0 = std::clamp(static_cast<int>(std::floor(left * s)), 0, wGl - 1);
  const int x1 = std::clamp(static_cast<int>(std::ceil(rightEdge * s)), 0, wGl - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor(top * s)), 0, hGl - 1);
  const int y1 = std::clamp(static_cast<int>(std::ceil(bottom * s)), 0, hGl - 1);
  long coloured = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const std::uint8_t* q = &buffer[(static_cast<std::size_t>(y) * wGl + x) * 4];
      if (std::max({q[0], q[1], q[2]}) - std::min({q[0], q[1], q[2]}) >= 10) ++coloured;
    }
  if (coloured == 0)
    throw RenderError("the surface image is blank: no coloured pixel where the mesh projects (GL " +
                      std::string(reinterpret_cast<const char*>(gl.GetString(GL_VERSION))) + ")");

  // Box filter down to the requested size; the copy owns its pixels.
  QImage image(size, QImage::Format_ARGB32_Premultiplied);
  const int n = s * s;
  for (int y = 0; y < size.height(); ++y) {
    QRgb* row = reinterpret_cast<QRgb*>(image.scanLine(y));
    for (int x = 0; x < size.width(); ++x) {
      int sum[3] = {0, 0, 0};
      for (int dy = 0; dy < s; ++dy)
        for (int dx = 0; dx < s; ++dx) {
          const std::uint8_t* q = &buffer[(static_cast<std::size_t>(s * y + dy) * wGl + (s * x + dx)) * 4];
          sum[0] += q[0], sum[1] += q[1], sum[2] += q[2];
        }
      row[x] = qRgb((sum[0] + n / 2) / n, (sum[1] + n / 2) / n, (sum[2] + n / 2) / n);
    }
  }
  return image;
}

// ---------------------------------------------------------------------------------------------
// QPainter: text and the colour bar.
void drawText(QPainter& painter, const TextItem& t) {
  painter.save();
  painter.translate(t.centre);
  painter.rotate(t.angleDeg);
  painter.setFont(t.font);
  painter.setPen(t.colour);
  painter.drawText(QRectF(-0.5 * t.size.width(), -0.5 * t.size.height(), t.size.width(), t.size.height()),
                   Qt::AlignCenter, t.text);
  painter.restore();
}

void drawColourBar(QPainter& painter, const Layout& L, const Mesh& mesh, const QString& zLabel) {
  const QRect& bar = L.colourBar;
  const Metrics& m = L.metrics;
  for (int row = 0; row < bar.height(); ++row) {
    const double t = 1.0 - (row + 0.5) / bar.height();
    painter.fillRect(QRect(bar.left(), bar.top() + row, bar.width(), 1), viridis(t));
  }
  painter.setRenderHint(QPainter::Antialiasing, true);
  painter.setPen(QPen(style().axis, m.thinLine));
  painter.setBrush(Qt::NoBrush);
  const QRectF frame(bar.left(), bar.top(), bar.width(), bar.height());
  painter.drawRect(frame);
  double labelRight = frame.right() + m.tickLength;
  for (const Tick& tick : L.zTicks) {
    const double y = frame.bottom() - (tick.value - mesh.zLo) / (mesh.zHi - mesh.zLo) * frame.height();
    painter.setPen(QPen(style().axis, m.thinLine));
    painter.drawLine(QPointF(frame.right(), y), QPointF(frame.right() + m.tickLength, y));
    TextItem t = textItem(tick.label, m.tick, style().axis);
    t.centre = QPointF(frame.right() + m.tickLength + m.labelGap + 0.5 * t.size.width(), y);
    labelRight = std::max(labelRight, t.centre.x() + 0.5 * t.size.width());
    drawText(painter, t);
  }
  if (!zLabel.isEmpty()) {
    TextItem t = textItem(zLabel, m.label, QColor(0, 0, 0), -90.0);
    t.centre = QPointF(labelRight + 2.0 * m.labelGap + 0.5 * t.size.height(), frame.center().y());
    drawText(painter, t);
  }
}

}  // namespace

QImage renderSurface(const SurfaceData& data, QSize size) {
  validate(data, size);
  if (!QGuiApplication::instance())
    throw RenderError("renderSurface needs a QGuiApplication (or QApplication) for its text");
  {
    static std::mutex fontsMutex;  // registerFonts() is not safe to call concurrently
    const std::lock_guard<std::mutex> lock(fontsMutex);
    registerFonts();
  }
  const Mesh mesh = buildMesh(data);
  const Layout layout = layoutFor(data, mesh, size);
  QImage image = renderGeometry(mesh, layout, size);
  {
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing, true);
    painter.setRenderHint(QPainter::TextAntialiasing, true);
    for (const TextItem& t : layout.texts) drawText(painter, t);
    drawColourBar(painter, layout, mesh, data.zLabel);
  }
  return image.convertToFormat(QImage::Format_ARGB32);
}

}  // namespace koopinv::reports
