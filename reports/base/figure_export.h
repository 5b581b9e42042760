// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file figure_export.h
/// Writing figures to files: PNG at a given pixel size, and vector PDF. Every write is checked
/// (a failure throws), and files are written whole or not at all.
///
/// Determinism: the same figure gives byte-identical files. PNG is; Qt's PDF is made so by a
/// deterministic hash seed (set by the application before Qt starts), TZ=UTC, and the creation
/// date set in place to the run's own time (pinPdfCreationDate), so the date in the file is true
/// and the bytes depend on the stored run alone.

#include <QByteArray>
#include <QDateTime>
#include <QSize>
#include <QString>

class QCPPainter;
class QCustomPlot;
class QImage;
class QRectF;
class QPdfWriter;

namespace koopinv::reports {

/// The zlib level of koopinv's PNGs. Measured on the paper's figures (1600 x 1000): level 3
/// takes about 10 ms a figure and makes files 3% larger than Qt's PNG writer (adaptive filters,
/// level 6: about 60 ms); level 6 would take about 22 ms, levels 1-2 save no time.
inline constexpr int kPngCompressionLevel = 3;

/// A PNG of `image`, lossless: 8-bit RGB, or RGBA when the image has an alpha channel (not
/// premultiplied), every row with filter type None, compressed by zlib at
/// kPngCompressionLevel, with the image's pixel density (pHYs) when it has one. No text chunks.
/// The same image gives the same bytes (zlib is deterministic at a given level). Throws
/// std::invalid_argument for a null image.
QByteArray encodePng(const QImage& image);

/// `plot` drawn into `image` (made RGB32 of `pixels` unless it is: an image kept from figure
/// to figure is drawn into in place) at twice its logical size, device pixel ratio 2: the
/// pixels of QCustomPlot::toPixmap(width / 2, height / 2, 2.0).
void rasterFigure(QCustomPlot& plot, QImage& image, QSize pixels);

/// Writes `plot` as a PNG of exactly `pixels` (rasterFigure, encodePng).
void savePng(QCustomPlot& plot, const QString& path, QSize pixels);

/// `plot`, of `logical` pixels, drawn by `painter` (a PDF page: vectors) into `box`, scaled to
/// its width.
void paintFigure(QCustomPlot& plot, QCPPainter& painter, const QRectF& box, QSize logical);

/// Writes `plot` as a one-page vector PDF of `logical` pixels at 96 dpi.
void savePdf(QCustomPlot& plot, const QString& path, QSize logical, const QString& title,
             const QDateTime& created);

/// The bytes of savePdf's file: `plot` as a one-page vector PDF of `logical` pixels at 96 dpi,
/// dated `created` (pinPdfCreationDate).
QByteArray plotPdf(QCustomPlot& plot, QSize logical, const QString& title, const QDateTime& created);

/// The bytes of saveImagePdf's file: a one-page PDF of `logical` pixels at 96 dpi holding `image`.
QByteArray imagePdf(const QImage& image, QSize logical, const QString& title, const QDateTime& created);

/// A raster figure (the OSMesa surface) as PNG, and as a one-page PDF of `logical` pixels at
/// 96 dpi holding the image.
void saveImagePng(const QImage& image, const QString& path);
void saveImagePdf(const QImage& image, const QString& path, QSize logical, const QString& title,
                  const QDateTime& created);

/// The settings of every PDF koopinv writes: 96 dpi (one figure pixel is 1/96 inch), no
/// margins (pages lay themselves out), creator koopinv, and the title.
void configurePdfWriter(QPdfWriter& writer, const QString& title);

/// Overwrites the digits of the /CreationDate of a PDF written by Qt with `created` (UTC), in
/// place, so no byte offset moves. Throws std::runtime_error when the field is not found.
void pinPdfCreationDate(QByteArray& pdf, const QDateTime& created);

}  // namespace koopinv::reports
