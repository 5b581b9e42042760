// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv compare end to end: the real binary on real reports of a real run (paper-disturbed),
// in a temporary directory. A report whose data differs is made as a user's change would make
// it: the stored series is edited with SQLite's own C API, then `koopinv report` draws it again.
// A report whose rendering alone differs is drawn with a fontconfig that switches off the
// antialiasing of text, as another machine's settings would.
//
// ctest runs each test in a process of its own: the reports are made lazily, only those a test
// needs (a run and its report take about 1.7 s, another report about 1.2 s).

#include "tests/cli/compare_cli.h"

namespace koopinv::testing::compare_cli {
namespace {

// --- equal ------------------------------------------------------------------------------------

TEST(Compare, IdenticalPngPdfAndDirectoriesCompareEqual) {
  Reports& r = reports();
  const QString ref = r.reference();
  const QString again = r.redrawn(QStringLiteral("again"));  // the same run drawn again

  const Outcome png = compare({in(ref, "fig1-tracking.png"), in(again, "fig1-tracking.png"), QStringLiteral("--out"), r.path(QStringLiteral("c-png"))});
  EXPECT_EQ(png.exitCode, 0) << png.out.toStdString() << png.err.toStdString();
  EXPECT_TRUE(png.out.contains("identical         fig1-tracking.png")) << png.out.toStdString();

  const QJsonObject pdf = compareJson({in(ref, "report.pdf"), in(again, "report.pdf"), QStringLiteral("--out"), r.path(QStringLiteral("c-pdf"))}, 0);
  const QJsonObject report = figure(pdf, QStringLiteral("report.pdf"));
  EXPECT_EQ(report[QStringLiteral("status")].toString(), QStringLiteral("identical"));
  EXPECT_EQ(report[QStringLiteral("kind")].toString(), QStringLiteral("pdf"));
  EXPECT_GE(report[QStringLiteral("pages")].toArray().size(), 4);
  for (const QJsonValue& page : report[QStringLiteral("pages")].toArray()) {
    EXPECT_EQ(page[QStringLiteral("rms")].toDouble(-1), 0.0);
    // A page of A4 (595.28 x 841.89 pt) at 100 dpi.
    EXPECT_EQ(page[QStringLiteral("new_size")].toArray(), (QJsonArray{826, 1169})) << page.toObject().keys().join(',').toStdString();
  }

  const QJsonObject dirs = compareJson({ref, again, QStringLiteral("--out"), r.path(QStringLiteral("c-dir"))}, 0);
  EXPECT_FALSE(dirs[QStringLiteral("differs")].toBool(true));
  const QJsonArray figures = dirs[QStringLiteral("figures")].toArray();
  EXPECT_EQ(figures.size(), 9);  // four figures (tracking, error, identification, input) as PNG and PDF, and report.pdf
  for (const QJsonValue& f : figures) {
    EXPECT_EQ(f[QStringLiteral("status")].toString(), QStringLiteral("identical")) << f[QStringLiteral("path")].toString().toStdString();
    if (f[QStringLiteral("path")].toString() != QStringLiteral("report.pdf")) {
      EXPECT_EQ(f[QStringLiteral("data")][QStringLiteral("verdict")].toString(), QStringLiteral("identical"));
    }
  }
  EXPECT_TRUE(dirs[QStringLiteral("missing")].toArray().isEmpty());
  EXPECT_TRUE(dirs[QStringLiteral("ignored")].toArray().isEmpty());
  // No pixel differs, so no diff image.
  EXPECT_EQ(QDir(r.path(QStringLiteral("c-dir"))).entryList(QDir::Files), QStringList{QStringLiteral("index.html")});
}

// --- data and pixels --------------------------------------------------------------------------

TEST(Compare, ASeriesChangedByASmallAmountIsCaughtByTheDataAndThePixelChecks) {
  Reports& r = reports();
  const QString out = r.path(QStringLiteral("c-changed"));
  const QJsonObject result = compareJson({r.reference(), r.changed(), QStringLiteral("--out"), out}, 1);
  EXPECT_TRUE(result[QStringLiteral("differs")].toBool());

  const QJsonObject tracking = figure(result, QStringLiteral("fig1-tracking.png"));
  EXPECT_EQ(tracking[QStringLiteral("status")].toString(), QStringLiteral("differs"));
  const QJsonObject data = tracking[QStringLiteral("data")].toObject();
  EXPECT_EQ(data[QStringLiteral("verdict")].toString(), QStringLiteral("differs"));
  const QJsonArray differences = data[QStringLiteral("differences")].toArray();
  ASSERT_EQ(differences.size(), 1);  // y_d only: t, y and C x are the same
  const QJsonObject yd = differences[0].toObject();
  EXPECT_EQ(yd[QStringLiteral("name")].toString(), QStringLiteral("default: y_d"));
  EXPECT_EQ(yd[QStringLiteral("index")].toInt(), 7000);
  EXPECT_DOUBLE_EQ(yd[QStringLiteral("t")].toDouble(), kBumpTime);
  EXPECT_NEAR(yd[QStringLiteral("max_abs_difference")].toDouble(), kBump, 1e-12);
  // The pixels: beyond the tolerance, where the bump is (t = 70 s lies right of the middle).
  const QJsonObject page = tracking[QStringLiteral("pages")].toArray()[0].toObject();
  EXPECT_GT(page[QStringLiteral("rms")].toDouble(), result[QStringLiteral("tolerance")].toDouble());
  EXPECT_FALSE(page[QStringLiteral("within_tolerance")].toBool(true));
  const QJsonArray region = page[QStringLiteral("changed_region")].toArray();
  ASSERT_EQ(region.size(), 4);
  EXPECT_GT(region[0].toInt(), 800);
  EXPECT_LT(region[0].toInt() + region[2].toInt(), 1600);
  EXPECT_LT(region[2].toInt(), 600);
  EXPECT_TRUE(QFileInfo::exists(page[QStringLiteral("diff_image")].toString()));
  EXPECT_EQ(page[QStringLiteral("diff_image")].toString(), QDir(out).filePath(QStringLiteral("fig1-tracking.png-diff.png")));
  EXPECT_EQ(QImage(page[QStringLiteral("diff_image")].toString()).size(), QSize(1600, 1000));

  // The error figure shows both errors changed; the identification figure is untouched.
  const QJsonObject error = figure(result, QStringLiteral("fig2-error.pdf"));
  EXPECT_EQ(error[QStringLiteral("status")].toString(), QStringLiteral("differs"));
  EXPECT_EQ(error[QStringLiteral("data")][QStringLiteral("differences")].toArray().size(), 2);
  EXPECT_GT(error[QStringLiteral("pages")][0][QStringLiteral("rms")].toDouble(), result[QStringLiteral("tolerance")].toDouble());
  EXPECT_EQ(figure(result, QStringLiteral("fig3-identification.png"))[QStringLiteral("status")].toString(), QStringLiteral("identical"));

  // In words: the series, its largest difference, where.
  const Outcome text = compare({in(r.reference(), "fig1-tracking.png"), in(r.changed(), "fig1-tracking.png"), QStringLiteral("--out"), out + QStringLiteral("-text")});
  EXPECT_EQ(text.exitCode, 1);
  EXPECT_TRUE(text.out.contains("differs           fig1-tracking.png")) << text.out.toStdString();
  EXPECT_TRUE(text.out.contains("\"default: y_d\": max |a - b| = 0.05")) << text.out.toStdString();
  EXPECT_TRUE(text.out.contains("at index 7000 (t = 70)")) << text.out.toStdString();
}

TEST(Compare, AChangeTooSmallForAnyPixelIsCaughtByTheDataCheckAlone) {
  Reports& r = reports();
  const QJsonObject result = compareJson({in(r.reference(), "fig1-tracking.png"), in(r.tiny(), "fig1-tracking.png"),
                                          QStringLiteral("--out"), r.path(QStringLiteral("c-tiny"))}, 1);
  const QJsonObject f = figure(result, QStringLiteral("fig1-tracking.png"));
  EXPECT_EQ(f[QStringLiteral("pages")][0][QStringLiteral("differing_pixels")].toInt(-1), 0);
  EXPECT_EQ(f[QStringLiteral("problems")].toArray(), QJsonArray{QStringLiteral("data differs")});
  const QJsonObject d = f[QStringLiteral("data")][QStringLiteral("differences")][0].toObject();
  EXPECT_EQ(d[QStringLiteral("index")].toInt(), 5000);
  EXPECT_EQ(d[QStringLiteral("differing_values")].toInt(), 1);
  EXPECT_NEAR(d[QStringLiteral("max_abs_difference")].toDouble(), 1e-9, 1e-15);
  // A stated data tolerance above it passes.
  const QJsonObject loose = compareJson({in(r.reference(), "fig1-tracking.png"), in(r.tiny(), "fig1-tracking.png"),
                                         QStringLiteral("--data-tolerance"), QStringLiteral("1e-6"), QStringLiteral("--out"),
                                         r.path(QStringLiteral("c-tiny2"))}, 0);
  EXPECT_EQ(figure(loose, QStringLiteral("fig1-tracking.png"))[QStringLiteral("data")][QStringLiteral("verdict")].toString(),
            QStringLiteral("within tolerance"));
}

TEST(Compare, AFigureWhoseTextAloneChangedSaysOnlyTextChanged) {
  Reports& r = reports();
  // The study renamed: the title and caption change, the data and the software do not.
  const Outcome retitled = compare({in(r.reference(), "fig1-tracking.png"), in(r.retitled(), "fig1-tracking.png"),
                                    QStringLiteral("--out"), r.path(QStringLiteral("c-retitled"))});
  EXPECT_TRUE(retitled.out.contains("data identical (4 series, every hash equal)")) << retitled.out.toStdString();
  EXPECT_TRUE(retitled.out.contains("only text changed (the title or caption: the sidecars differ in runs")) << retitled.out.toStdString();
  EXPECT_FALSE(retitled.out.contains("rendering alone")) << retitled.out.toStdString();
  EXPECT_TRUE(retitled.out.contains("note: runs:")) << retitled.out.toStdString();
  // Text drawn otherwise (another machine's fontconfig), the sidecars the same: not "only text".
  const Outcome aliased = compare({in(r.reference(), "fig1-tracking.png"), in(r.textAliased(), "fig1-tracking.png"),
                                   QStringLiteral("--out"), r.path(QStringLiteral("c-aliased-text"))});
  EXPECT_FALSE(aliased.out.contains("only text changed")) << aliased.out.toStdString();
  EXPECT_TRUE(aliased.out.contains("rendering alone")) << aliased.out.toStdString();
}

TEST(Compare, AChangeOfTheRenderingAloneHasIdenticalDataAndAPixelDifference) {
  Reports& r = reports();
  // Text drawn without antialiasing (another machine's fontconfig): the numbers are the same.
  const Outcome text = compare({in(r.reference(), "fig1-tracking.png"), in(r.textAliased(), "fig1-tracking.png"),
                                QStringLiteral("--out"), r.path(QStringLiteral("c-aliased"))});
  EXPECT_EQ(text.exitCode, 1) << text.out.toStdString();
  EXPECT_TRUE(text.out.contains("data identical (4 series, every hash equal)")) << text.out.toStdString();
  EXPECT_TRUE(text.out.contains("the plotted numbers are the same: the pixels changed in the rendering alone")) << text.out.toStdString();
  // Measured for the calibration (reports/compare/figure_comparison.h): text antialiasing off is far above it.
  const QJsonObject result = compareJson({in(r.reference(), "fig1-tracking.png"), in(r.textAliased(), "fig1-tracking.png"),
                                          QStringLiteral("--out"), r.path(QStringLiteral("c-aliased"))}, 1);
  const QJsonObject f = figure(result, QStringLiteral("fig1-tracking.png"));
  const double rms = f[QStringLiteral("pages")][0][QStringLiteral("rms")].toDouble();
  std::cout << "text antialiasing off, Figure 1: RMS " << rms << "\n";
  EXPECT_GT(rms, 2.0 * result[QStringLiteral("tolerance")].toDouble());
  EXPECT_EQ(f[QStringLiteral("data")][QStringLiteral("verdict")].toString(), QStringLiteral("identical"));
  EXPECT_EQ(f[QStringLiteral("problems")].toArray().size(), 1);

  // With another renderer named in the sidecar, the note says which.
  const QString other = r.path(QStringLiteral("other-renderer"));
  QDir().mkpath(other);
  writeFile(QDir(other).filePath(QStringLiteral("fig1-tracking.png")), readFile(in(r.textAliased(), "fig1-tracking.png")));
  QJsonObject sidecar = parseObject(readFile(in(r.textAliased(), "fig1-tracking.json")));
  sidecar[QStringLiteral("renderer")] = QStringLiteral("koopinv 9.9.9 (elsewhere)");
  writeFile(QDir(other).filePath(QStringLiteral("fig1-tracking.json")), QJsonDocument(sidecar).toJson());
  const Outcome noted = compare({in(r.reference(), "fig1-tracking.png"), QDir(other).filePath(QStringLiteral("fig1-tracking.png")),
                                 QStringLiteral("--tolerance"), QStringLiteral("25"), QStringLiteral("--out"), r.path(QStringLiteral("c-noted"))});
  EXPECT_EQ(noted.exitCode, 0) << noted.out.toStdString();
  EXPECT_TRUE(noted.out.contains("within tolerance  fig1-tracking.png")) << noted.out.toStdString();
  EXPECT_TRUE(noted.out.contains("data identical")) << noted.out.toStdString();
  EXPECT_TRUE(QRegularExpression(QStringLiteral("note: renderer: \"koopinv [^\"]+\" -> \"koopinv 9.9.9 \\(elsewhere\\)\""))
                  .match(QString::fromUtf8(noted.out))
                  .hasMatch())
      << noted.out.toStdString();
}

// --- sizes, bad input -------------------------------------------------------------------------

TEST(Compare, AFigureWhoseSizeChangedDiffers) {
  Reports& r = reports();
  const QString smaller = r.path(QStringLiteral("small/fig1-tracking.png"));
  QDir().mkpath(QFileInfo(smaller).absolutePath());
  ASSERT_TRUE(QImage(in(r.reference(), "fig1-tracking.png")).scaled(1600, 900).save(smaller));
  const Outcome text = compare({in(r.reference(), "fig1-tracking.png"), smaller, QStringLiteral("--out"), r.path(QStringLiteral("c-size"))});
  EXPECT_EQ(text.exitCode, 1);
  EXPECT_TRUE(text.out.contains("size 1600 x 1000 -> 1600 x 900: not compared pixel by pixel")) << text.out.toStdString();
  const QJsonObject result = compareJson({in(r.reference(), "fig1-tracking.png"), smaller, QStringLiteral("--out"), r.path(QStringLiteral("c-size"))}, 1);
  const QJsonObject page = figure(result, QStringLiteral("fig1-tracking.png"))[QStringLiteral("pages")][0].toObject();
  EXPECT_TRUE(page[QStringLiteral("rms")].isNull());
  EXPECT_EQ(page[QStringLiteral("new_size")].toArray(), (QJsonArray{1600, 900}));
  EXPECT_TRUE(page[QStringLiteral("diff_image")].isNull());
}

TEST(Compare, BadInputIsNamedAndExitsTwoWritingNothing) {
  Reports& r = reports();
  const QString ref = r.reference();
  const QByteArray png = readFile(in(ref, "fig1-tracking.png"));
  const QString cut = r.path(QStringLiteral("bad/cut.png")), text = r.path(QStringLiteral("bad/notes.txt"));
  writeFile(cut, png.left(png.size() / 2));
  writeFile(text, "not a figure\n");
  const QString out = r.path(QStringLiteral("c-bad"));
  const auto expectError = [&](const QStringList& arguments, const QString& message) {
    const Outcome o = compare(arguments + QStringList{QStringLiteral("--out"), out});
    EXPECT_EQ(o.exitCode, 2) << arguments.join(' ').toStdString() << "\n" << o.out.toStdString();
    EXPECT_TRUE(o.err.startsWith(("koopinv: error: " + message).toUtf8())) << o.err.toStdString() << "\nexpected: " << message.toStdString();
    EXPECT_TRUE(o.out.isEmpty()) << o.out.toStdString();
  };
  expectError({in(ref, "fig1-tracking.png"), cut},
              QStringLiteral("%1: truncated PNG: the file ends at byte %2, inside the IDAT chunk").arg(cut).arg(png.size() / 2));
  expectError({text, in(ref, "fig1-tracking.png")},
              QStringLiteral("%1: not a PNG or PDF file (expected a figure: a PNG image or a PDF)").arg(text));
  expectError({ref, r.path(QStringLiteral("no-such-dir"))}, QStringLiteral("%1: no such file or directory").arg(r.path(QStringLiteral("no-such-dir"))));
  expectError({in(ref, "fig1-tracking.png"), ref},
              QStringLiteral("compare: expected two PNG files, two PDF files or two directories, got a PNG file (%1) and a directory (%2)")
                  .arg(in(ref, "fig1-tracking.png"), ref));
  expectError({in(ref, "fig1-tracking.png"), in(ref, "fig1-tracking.pdf")},
              QStringLiteral("compare: expected two PNG files, two PDF files or two directories, got a PNG file"));
  expectError({ref, ref, QStringLiteral("--tolerance"), QStringLiteral("-1")},
              QStringLiteral("--tolerance: expected a non-negative number (an RMS on 0-255 pixel values), got '-1'"));
  expectError({ref, ref, QStringLiteral("--tolerance"), QStringLiteral("abc")},
              QStringLiteral("--tolerance: expected a non-negative number (an RMS on 0-255 pixel values), got 'abc'"));
  expectError({ref}, QStringLiteral("compare: expected REF and NEW (two PNG files, two PDF files or two directories), got 1 argument(s)"));

  const Outcome into = compare({ref, r.path(QStringLiteral("bad")), QStringLiteral("--out"), ref + QStringLiteral("/")});
  EXPECT_EQ(into.exitCode, 2);
  EXPECT_TRUE(into.err.startsWith(QStringLiteral("koopinv: error: --out: expected a folder other than REF and NEW, got '%1/'").arg(ref).toUtf8()))
      << into.err.toStdString();

  // A bad file inside a directory: named, and nothing written (no summary page, no diff image).
  const QString broken = r.path(QStringLiteral("broken"));
  copyTree(ref, broken);
  writeFile(QDir(broken).filePath(QStringLiteral("fig2-error.png")), png.left(1000));
  writeFile(QDir(broken).filePath(QStringLiteral("fig1-tracking.json")), "{\"series\": 3}");
  const Outcome o = compare({ref, broken, QStringLiteral("--out"), out});
  EXPECT_EQ(o.exitCode, 2);
  EXPECT_TRUE(o.err.contains("broken/fig1-tracking.json: not a koopinv figure sidecar (expected a \"series\" array)") ||
              o.err.contains("broken/fig2-error.png: truncated PNG"))
      << o.err.toStdString();
  EXPECT_FALSE(QFileInfo::exists(out)) << "bad input wrote " << out.toStdString();
}

}  // namespace
}  // namespace koopinv::testing::compare_cli
