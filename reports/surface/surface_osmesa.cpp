// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/surface/surface_osmesa.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <GL/osmesa.h>  // also declares the OSMesa and gl* prototypes: used only through decltype below
#include <dlfcn.h>

#include <QColor>
#include <QPointF>
#include <QString>

#include "reports/base/style.h"
#include "reports/surface/surface_data.h"

namespace koopinv::reports::surface {
namespace {

// ---------------------------------------------------------------------------------------------
// OSMesa, loaded the first time a surface is drawn. libOSMesa maps LLVM and z3: linked, it
// would cost every report, and every other command of the drawing module, tens of milliseconds
// of start-up for a figure few reports have. KOOPINV_OSMESA_LIBRARY is its soname (CMake).
struct OsmesaLibrary {
  decltype(&::OSMesaGetProcAddress) GetProcAddress = nullptr;
  decltype(&::OSMesaCreateContextAttribs) CreateContextAttribs = nullptr;
  decltype(&::OSMesaMakeCurrent) MakeCurrent = nullptr;
  decltype(&::OSMesaDestroyContext) DestroyContext = nullptr;
  decltype(&::OSMesaPixelStore) PixelStore = nullptr;
};

OsmesaLibrary loadOsmesa() {
  // Kept loaded for the life of the process, as a linked library would be.
  void* handle = dlopen(KOOPINV_OSMESA_LIBRARY, RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) throw RenderError(std::string("cannot load OSMesa (" KOOPINV_OSMESA_LIBRARY "): ") + dlerror());
  OsmesaLibrary library;
  const auto symbol = [handle](const char* name) {
    void* address = dlsym(handle, name);
    if (address == nullptr) throw RenderError(std::string(KOOPINV_OSMESA_LIBRARY " has no ") + name);
    return address;
  };
  library.GetProcAddress = reinterpret_cast<decltype(library.GetProcAddress)>(symbol("OSMesaGetProcAddress"));
  library.CreateContextAttribs = reinterpret_cast<decltype(library.CreateContextAttribs)>(symbol("OSMesaCreateContextAttribs"));
  library.MakeCurrent = reinterpret_cast<decltype(library.MakeCurrent)>(symbol("OSMesaMakeCurrent"));
  library.DestroyContext = reinterpret_cast<decltype(library.DestroyContext)>(symbol("OSMesaDestroyContext"));
  library.PixelStore = reinterpret_cast<decltype(library.PixelStore)>(symbol("OSMesaPixelStore"));
  return library;
}

const OsmesaLibrary& osmesa() {
  static const OsmesaLibrary library = loadOsmesa();
  return library;
}

// ---------------------------------------------------------------------------------------------
// GL through OSMesaGetProcAddress only (see the link-order note in surface_renderer.h).
// decltype(&::glX) names the type of the prototype without referring to the symbol.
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
  gl.name = reinterpret_cast<decltype(gl.name)>(osmesa().GetProcAddress("gl" #name));             \
  if (!gl.name) throw RenderError("OSMesaGetProcAddress found no gl" #name);
  KOOPINV_GL_FUNCTIONS(KOOPINV_GL_LOAD)
#undef KOOPINV_GL_LOAD
  return gl;
}
#undef KOOPINV_GL_FUNCTIONS

// ---------------------------------------------------------------------------------------------
// Supersampling, light and colours.
constexpr int kSupersample = 2;          ///< GL renders at this multiple of the requested size
constexpr double kAmbient = 0.4;
constexpr double kDiffuse = 0.6;
const QColor kBackground(255, 255, 255);
const QColor kPane(243, 243, 243);
const QColor kPaneEdge(175, 175, 175);

// ---------------------------------------------------------------------------------------------
// Context and drawing.
struct OsmesaContext {
  OSMesaContext context = nullptr;
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;
  OsmesaContext() {
    const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                              OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
    context = osmesa().CreateContextAttribs(attributes, nullptr);
    if (!context) throw RenderError("OSMesaCreateContextAttribs failed: OSMesa cannot make an RGBA context with a depth buffer");
  }
  ~OsmesaContext() {
    osmesa().MakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    osmesa().DestroyContext(context);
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

}  // namespace

/// Renders the geometry at kSupersample times `size` and returns it box-filtered to `size`.
QImage renderGeometry(const Mesh& mesh, const Layout& L, QSize size) {
  static std::mutex osmesaMutex;
  const std::lock_guard<std::mutex> lock(osmesaMutex);

  const int s = kSupersample;
  const int wGl = s * size.width(), hGl = s * size.height();
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(wGl) * hGl * 4);
  const OsmesaContext context;  // after the buffer: released before it
  if (!osmesa().MakeCurrent(context.context, buffer.data(), GL_UNSIGNED_BYTE, wGl, hGl))
    throw RenderError("OSMesaMakeCurrent failed for a " + std::to_string(wGl) + " x " + std::to_string(hGl) + " buffer");
  osmesa().PixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer is the top of the image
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

}  // namespace koopinv::reports::surface
