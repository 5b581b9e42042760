// SPDX-License-Identifier: GPL-3.0-or-later
// common/: the texts every command and report shares (compact JSON, JSON leaves by path, the
// shortest number text), the float64 codec of stored series, and InputError's message.

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonObject>

#include "common/errors.h"
#include "common/float64_bytes.h"
#include "common/json_text.h"
#include "common/shortest_text.h"

namespace koopinv {
namespace {

TEST(JsonText, CompactTextOfEveryKindOfValue) {
  EXPECT_EQ(compactJson(QJsonValue(0.5)), QStringLiteral("0.5"));
  EXPECT_EQ(compactJson(QJsonValue(QStringLiteral("foh"))), QStringLiteral("\"foh\""));
  EXPECT_EQ(compactJson(QJsonArray{50.5, 100}), QStringLiteral("[50.5,100]"));
  EXPECT_EQ(compactJson(QJsonObject{{QStringLiteral("w"), 0}}), QStringLiteral("{\"w\":0}"));
  EXPECT_EQ(jsonNumber(std::nan("")), QJsonValue());
  EXPECT_EQ(jsonNumber(std::numeric_limits<double>::infinity()), QJsonValue());
  EXPECT_EQ(jsonNumber(2.0), QJsonValue(2.0));
}

TEST(JsonText, LeavesByPathEnterArraysOfObjectsOnlyWhenAsked) {
  const QJsonObject document{{QStringLiteral("a"), QJsonObject{{QStringLiteral("b"), 1}}},
                             {QStringLiteral("cases"), QJsonArray{QJsonObject{{QStringLiteral("label"), QStringLiteral("x")}}}},
                             {QStringLiteral("window"), QJsonArray{0, 1}}};
  const auto flat = jsonLeaves(document, false);
  ASSERT_EQ(flat.size(), 3u);
  EXPECT_EQ(flat[0].first, QStringLiteral("a.b"));
  EXPECT_EQ(flat[1].first, QStringLiteral("cases"));
  EXPECT_EQ(flat[2].first, QStringLiteral("window"));
  const auto deep = jsonLeaves(document, true);
  ASSERT_EQ(deep.size(), 3u);
  EXPECT_EQ(deep[1].first, QStringLiteral("cases[0].label"));
  EXPECT_EQ(deep[1].second, QJsonValue(QStringLiteral("x")));
  EXPECT_EQ(deep[2].first, QStringLiteral("window")) << "an array of numbers is a leaf";
}

TEST(ShortestText, ReadsBackToTheSameDouble) {
  EXPECT_EQ(shortestText(0.5), QStringLiteral("0.5"));
  EXPECT_EQ(shortestText(0.49), QStringLiteral("0.49"));
  EXPECT_EQ(shortestText(1e-5), QStringLiteral("1e-05"));
  for (const double x : {0.1, 1.0 / 3.0, 6.02214076e23, 5e-324, -2.5e-7, 123456789.125})
    EXPECT_EQ(shortestText(x).toDouble(), x) << shortestText(x).toStdString();
}

TEST(Float64Bytes, EveryDoubleRoundTripsBitForBitInLittleEndianOrder) {
  const Eigen::RowVectorXd values{{-0.0, 1.0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::denorm_min(),
                                   std::bit_cast<double>(std::uint64_t{0x7ff8000000000123}), -1e308}};
  const std::string bytes = float64Bytes(values);
  ASSERT_EQ(bytes.size(), 6u * 8u);
  // 1.0 is 0x3ff0000000000000: its last byte, 0x3f, comes last (little-endian).
  EXPECT_EQ(static_cast<unsigned char>(bytes[15]), 0x3f);
  EXPECT_EQ(static_cast<unsigned char>(bytes[8]), 0x00);
  const Eigen::RowVectorXd back = fromFloat64Bytes(bytes.data(), bytes.size());
  ASSERT_EQ(back.size(), values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back(i)), std::bit_cast<std::uint64_t>(values(i))) << "value " << i;
  EXPECT_THROW(fromFloat64Bytes(bytes.data(), 7), std::invalid_argument);
}

TEST(InputError, TheMessageIsThePathThenTheReason) {
  const InputError withPath(QStringLiteral("identification.samples.count"), QStringLiteral("expected a positive integer, got -3"));
  EXPECT_STREQ(withPath.what(), "identification.samples.count: expected a positive integer, got -3");
  EXPECT_EQ(withPath.path(), QStringLiteral("identification.samples.count"));
  EXPECT_EQ(withPath.reason(), QStringLiteral("expected a positive integer, got -3"));
  EXPECT_STREQ(InputError(QString(), QStringLiteral("no path")).what(), "no path");
}

}  // namespace
}  // namespace koopinv
