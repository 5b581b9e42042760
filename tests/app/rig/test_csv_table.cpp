// SPDX-License-Identifier: GPL-3.0-or-later
// Numeric CSV files (app/rig/csv_table.h): lossless writing, what is tolerated (a byte-order mark,
// Windows line ends, blank lines, spaces, optional columns) and what is refused, with the line.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "app/rig/csv_table.h"
#include "common/errors.h"

namespace koopinv::app {
namespace {

std::string errorOf(const QByteArray& text, const QStringList& optional = {}) {
  try {
    parseCsv(text, "m.csv", {"t", "y"}, optional);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Csv, WritesEveryDoubleSoThatItReadsBackExactly) {
  const std::vector<double> values = {0.1 + 0.2, -0.0, 5e-324, std::numeric_limits<double>::max(), 1.0 / 3.0, 49 * 0.01};
  const std::vector<double> index = {0, 1, 2, 3, 4, 5};
  const CsvTable table = parseCsv(csvText({"t", "y"}, {index, values}), "m.csv", {"t", "y"});
  ASSERT_EQ(table.rows(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(table.column("y")[i], values[i]) << i;
    EXPECT_EQ(std::signbit(table.column("y")[i]), std::signbit(values[i])) << i;
  }
  const std::vector<std::vector<double>> one(1, std::vector<double>(1, 0.49));
  EXPECT_TRUE(csvText({"t"}, one).contains("\n0.49\n"));  // the shortest text, not 17 digits
}

TEST(Csv, ToleratesByteOrderMarkWindowsLineEndsBlankLinesAndSpaces) {
  const CsvTable table = parseCsv("\xEF\xBB\xBFt, y\r\n\r\n0, 1.5\r\n 0.01 ,2\r\n\r\n", "m.csv", {"t", "y"});
  EXPECT_EQ(table.rows(), 2u);
  EXPECT_EQ(table.column("y")[1], 2.0);
  EXPECT_EQ(table.lines, (std::vector<int>{3, 4}));  // file lines, for messages
}

TEST(Csv, OptionalColumnsMayFollowInAnyOrder) {
  const CsvTable table = parseCsv("t,y,y2,y1\n0,1,2,3\n", "m.csv", {"t", "y"}, {"y1", "y2"});
  EXPECT_TRUE(table.has("y1"));
  EXPECT_EQ(table.column("y1")[0], 3.0);
  EXPECT_EQ(errorOf("t,y,y1,y1\n0,1,2,3\n", {"y1"}), R"(m.csv:1: expected the header t,y (then any of y1), got "t,y,y1,y1" (column y1 appears twice))");
}

TEST(Csv, RefusesWhatCannotBeReadNamingTheLine) {
  EXPECT_EQ(errorOf(""), "m.csv:1: expected the header t,y, got an empty file");
  EXPECT_EQ(errorOf("t,y\n"), "m.csv:2: expected at least one row of numbers after the header, got none");
  EXPECT_EQ(errorOf("t,y\n0,1\n0.01,abc\n"), R"(m.csv:3: column y: expected a finite number, got "abc")");
  EXPECT_EQ(errorOf("t,y\n0,1\n0.01,inf\n"), R"(m.csv:3: column y: expected a finite number, got "inf")");
  EXPECT_EQ(errorOf("t,y\n0\n"), "m.csv:2: expected 2 cells (t,y), got 1");
  EXPECT_EQ(errorOf("T,Y\n0,1\n"), R"(m.csv:1: expected the header t,y, got "T,Y" (column t is missing))");
}

}  // namespace
}  // namespace koopinv::app
