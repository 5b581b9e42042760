// SPDX-License-Identifier: GPL-3.0-or-later
// reports/sidecar, read back: the checks that name the file and the field, the values decoded
// bit for bit, the names of repeated series, the sidecar path of a figure, and the message of a
// missing sidecar.

#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QTemporaryDir>

#include "common/errors.h"
#include "reports/base/sidecar.h"
#include "tests/reports/compare/compare_test_support.h"

namespace koopinv::reports {
namespace {

using testing::writeFile;
using testing::bitsOf;
using testing::littleEndian;
using testing::seriesJson;
using testing::seriesOfBytes;
using testing::sidecar;

const std::vector<double> kY{0.0, 0.25, 0.5, 0.75};

TEST(ReadSidecar, NamesTheFileAndTheFieldThatIsWrong) {
  const QTemporaryDir dir;
  const QString path = dir.filePath(QStringLiteral("fig1.json"));
  const auto message = [&](const QByteArray& bytes) {
    writeFile(path, bytes);
    try {
      readSidecar(path);
    } catch (const InputError& error) {
      return QString::fromUtf8(error.what());
    }
    return QString();
  };
  EXPECT_TRUE(message("{\"series\": [").startsWith(path + QStringLiteral(": not a JSON document")));
  EXPECT_EQ(message("{\"figure\": 1}"), path + QStringLiteral(": not a koopinv figure sidecar (expected a \"series\" array)"));
  QJsonObject bad = seriesJson(QStringLiteral("y"), {1.0, 2.0});
  bad[QStringLiteral("count")] = 3;
  EXPECT_EQ(message(QJsonDocument(QJsonObject{{QStringLiteral("series"), QJsonArray{bad}}}).toJson()),
            path + QStringLiteral(": series[0].float64_le_base64: holds 16 bytes, expected 8 x count = 24"));
  QJsonObject edited = seriesJson(QStringLiteral("y"), {1.0, 2.0});
  edited[QStringLiteral("float64_le_base64")] = seriesJson(QStringLiteral("y"), {1.0, 2.5})[QStringLiteral("float64_le_base64")];
  EXPECT_EQ(message(QJsonDocument(QJsonObject{{QStringLiteral("series"), QJsonArray{edited}}}).toJson()),
            path + QStringLiteral(": series[0].sha256: does not match the values of float64_le_base64 (was the sidecar edited?)"));
  EXPECT_EQ(message(QJsonDocument(sidecar({{"y", kY}})).toJson()), QString());
}

TEST(ReadSidecar, EveryFieldOfASeriesIsChecked) {
  const auto message = [](const QJsonValue& series) {
    return testing::messageOf<InputError>(
        [&] { sidecarSeries(QJsonObject{{QStringLiteral("series"), QJsonArray{series}}}, QStringLiteral("s.json")); });
  };
  QJsonObject good = seriesJson(QStringLiteral("y"), {1.0});
  EXPECT_EQ(message(good), QString());
  EXPECT_EQ(message(3), QStringLiteral("s.json: series[0]: expected an object"));
  QJsonObject s = good;
  s[QStringLiteral("name")] = 1;
  EXPECT_EQ(message(s), QStringLiteral("s.json: series[0].name: expected a string"));
  for (const QJsonValue& count : {QJsonValue(-1), QJsonValue(1.5), QJsonValue(QStringLiteral("1")), QJsonValue(2e12)}) {
    s = good;
    s[QStringLiteral("count")] = count;
    EXPECT_EQ(message(s), QStringLiteral("s.json: series[0].count: expected a non-negative integer"));
  }
  s = good;
  s.remove(QStringLiteral("float64_le_base64"));
  EXPECT_EQ(message(s), QStringLiteral("s.json: series[0].float64_le_base64: expected a base64 string"));
  s[QStringLiteral("float64_le_base64")] = QStringLiteral("not base64!");
  EXPECT_EQ(message(s), QStringLiteral("s.json: series[0].float64_le_base64: not valid base64"));
  // Without a sha256 the values are taken as they are.
  s = seriesJson(QStringLiteral("y"), {1.0, 2.0});
  s.remove(QStringLiteral("sha256"));
  EXPECT_EQ(message(s), QString());
}

TEST(ReadSidecar, ValuesAreDecodedBitForBit) {
  // -0, both infinities, a quiet NaN with a payload, a signalling NaN, the smallest denormal,
  // a negative NaN with a payload, and the largest double.
  const std::vector<std::uint64_t> bits{0x8000000000000000u, 0x7ff0000000000000u, 0xfff0000000000000u, 0x7ff8000000000001u,
                                        0x7ff0000000000002u, 0x0000000000000001u, 0xfff8dead00000000u, 0x7fefffffffffffffu};
  const QByteArray bytes = littleEndian(bits);
  const std::vector<SidecarSeries> series =
      sidecarSeries(QJsonObject{{QStringLiteral("series"), QJsonArray{seriesOfBytes(QStringLiteral("y"), bytes)}}}, QStringLiteral("s"));
  ASSERT_EQ(series.size(), 1u);
  EXPECT_EQ(series[0].bytes, bytes);
  ASSERT_EQ(series[0].values.size(), static_cast<Eigen::Index>(bits.size()));
  for (std::size_t i = 0; i < bits.size(); ++i) EXPECT_EQ(bitsOf(series[0].values(static_cast<Eigen::Index>(i))), bits[i]) << i;
}

TEST(ReadSidecar, SeriesOfOneNameAreToldApartByTheirOrder) {
  const QJsonObject document{{QStringLiteral("series"), QJsonArray{seriesJson(QStringLiteral("y"), {1.0}), seriesJson(QStringLiteral("t"), {2.0}),
                                                                   seriesJson(QStringLiteral("y"), {3.0}), seriesJson(QStringLiteral("y"), {4.0})}}};
  const std::vector<SidecarSeries> series = sidecarSeries(document, QStringLiteral("s"));
  ASSERT_EQ(series.size(), 4u);
  EXPECT_EQ(series[0].name, QStringLiteral("y"));
  EXPECT_EQ(series[1].name, QStringLiteral("t"));
  EXPECT_EQ(series[2].name, QStringLiteral("y (2)"));
  EXPECT_EQ(series[3].name, QStringLiteral("y (3)"));
  EXPECT_EQ(series[3].values(0), 4.0);
}

TEST(ReadSidecar, AWrittenSidecarReadsBack) {
  Sidecar written;
  written.figure = QStringLiteral("fig1-tracking");
  written.series = {{QStringLiteral("default: t"), Eigen::RowVectorXd::LinSpaced(5, 0.0, 2.0)},
                    {QStringLiteral("default: y"), (Eigen::RowVectorXd(3) << -0.0, 1e-310, std::numeric_limits<double>::quiet_NaN()).finished()}};
  const QTemporaryDir dir;
  const QString path = dir.filePath(QStringLiteral("fig1-tracking.json"));
  writeFile(path, QJsonDocument(sidecarJson(written)).toJson());
  const QJsonObject read = readSidecar(path);
  EXPECT_EQ(read, sidecarJson(written));
  const std::vector<SidecarSeries> series = sidecarSeries(read, path);
  ASSERT_EQ(series.size(), 2u);
  for (std::size_t k = 0; k < series.size(); ++k) {
    EXPECT_EQ(series[k].name, written.series[k].name);
    ASSERT_EQ(series[k].values.size(), written.series[k].values.size());
    for (Eigen::Index i = 0; i < series[k].values.size(); ++i) EXPECT_EQ(bitsOf(series[k].values(i)), bitsOf(written.series[k].values(i)));
  }
}

TEST(SidecarPath, TheExtensionIsReplacedByJson) {
  EXPECT_EQ(sidecarPath(QStringLiteral("out/fig1-tracking.png")), QStringLiteral("out/fig1-tracking.json"));
  EXPECT_EQ(sidecarPath(QStringLiteral("a.b/fig2.PDF")), QStringLiteral("a.b/fig2.json"));
  EXPECT_EQ(sidecarPath(QStringLiteral("dir/figure")), QStringLiteral("dir/figure.json"));
}

TEST(ReadSidecar, AMissingFileIsNamed) {
  const QTemporaryDir dir;
  const QString none = dir.filePath(QStringLiteral("none.json"));
  EXPECT_EQ(testing::messageOf<InputError>([&] { readSidecar(none); }), none + QStringLiteral(": no such file or directory"));
}

}  // namespace
}  // namespace koopinv::reports
