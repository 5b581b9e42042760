// SPDX-License-Identifier: GPL-3.0-or-later
// Numeric CSV files (app/rig/csv_table.h): lossless writing, what is tolerated (a byte-order mark,
// Windows line ends, blank lines, spaces, optional columns) and what is refused, with the line.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <QLocale>
#include <QString>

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

/// What the reading of one cell must give: QString::toDouble of the cell trimmed, when it is a
/// finite number (the rule csv_table.h states, and what koopinv has always read).
struct QtReading {
  bool ok = false;
  double value = 0.0;
};

QtReading qtReading(const QByteArray& cell) {
  QtReading reading;
  reading.value = QString::fromUtf8(cell).trimmed().toDouble(&reading.ok);
  reading.ok = reading.ok && std::isfinite(reading.value);
  return reading;
}

/// Cells of every shape: the shortest and the 17-digit text of doubles over the whole range, and
/// what a hand or another program writes (signs, exponents, leading zeros, long mantissas, the
/// edges of the range, subnormals, overflow, underflow, text).
std::vector<QByteArray> cellsOfEveryShape() {
  std::vector<QByteArray> cells = {
      "0", "-0", "0.0", "-0.0e5", "007", "1e5", "1E+05", "1e-05", "2.5E-3", "+1", "+0", ".5", "5.", "-.5", "1.e3", "1e", "1e+",
      "--1", "1-", "0x10", "1_0", "inf", "-inf", "nan", "NaN", "infinity", "1e400", "-1e400", "1e-400", "4.9e-324", "5e-324",
      "2.2250738585072014e-308", "2.2250738585072011e-308", "1.7976931348623157e308", "1.7976931348623159e308",
      "9007199254740993", "0.1000000000000000055511151231257827", "123456789012345678901234567890",
      "0.000000000000000000000000000000000000001", "1e-310", "-1e-320", "1e0000000000000000005", " 1 ", "\t2\t",
      "\xC2\xA0" "3", "4\xC2\xA0", "1 2", "", " ", "1.5.5", "e5", "1e5.5", "0000.0000", "-00012.50e-0001"};
  std::uint64_t state = 12345;  // a fixed seed: the same cells every run
  const auto next = [&] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  };
  for (int i = 0; i < 20000; ++i) {
    std::uint64_t bits = next();
    if (i % 4 == 0) bits &= 0x800fffffffffffffull, bits |= static_cast<std::uint64_t>(1023 + static_cast<int>(next() % 40) - 20) << 52;
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    cells.push_back(QByteArray::number(x, 'g', 17));
    cells.push_back(QByteArray::number(x, 'g', QLocale::FloatingPointShortest));
    cells.push_back(QByteArray::number(x, 'e', static_cast<int>(next() % 20)));
    cells.push_back(QByteArray::number(x, 'f', static_cast<int>(next() % 12)));
  }
  return cells;
}

TEST(Csv, ReadsEveryCellAsQtReadsItAndRefusesWhatItRefuses) {
  for (const QByteArray& cell : cellsOfEveryShape()) {
    const QtReading expected = qtReading(cell);
    const QByteArray text = "t,y\n0," + cell + "\n";
    if (expected.ok) {
      CsvTable table;
      ASSERT_NO_THROW(table = parseCsv(text, "m.csv", {"t", "y"})) << cell.toStdString();
      ASSERT_EQ(table.rows(), 1u) << cell.toStdString();
      const double read = table.column("y")[0];
      // Bit for bit: the sign of zero too.
      ASSERT_EQ(std::memcmp(&read, &expected.value, sizeof read), 0) << cell.toStdString() << ": " << read << " != " << expected.value;
    } else {
      const std::string error = errorOf(text);
      ASSERT_NE(error.find("m.csv:2: column y: expected a finite number, got "), std::string::npos) << cell.toStdString() << ": " << error;
    }
  }
}

TEST(Csv, ALongFileReadsAsItsLinesReadOneByOne) {
  // Plain rows, rows Qt alone reads (+1, .5) and blank lines, mixed: the same values and lines.
  QByteArray text = "t,y\n";
  std::vector<double> t, y;
  std::vector<int> lines;
  int line = 1;
  for (int k = 0; k < 3000; ++k) {
    const double value = std::sin(0.01 * k) * std::pow(10.0, k % 7 - 3);
    QByteArray cell = QByteArray::number(value, 'g', 17);
    if (k % 11 == 0 && value >= 0) cell = "+" + cell;
    if (k % 13 == 0) text += "\r\n", ++line;
    text += QByteArray::number(k) + " , " + cell + (k % 5 == 0 ? "\r\n" : "\n");
    ++line;
    t.push_back(k);
    y.push_back(qtReading(cell).value);
    lines.push_back(line);
  }
  const CsvTable table = parseCsv(text, "m.csv", {"t", "y"});
  EXPECT_EQ(table.column("t"), t);
  EXPECT_EQ(table.column("y"), y);
  EXPECT_EQ(table.lines, lines);
  EXPECT_EQ(errorOf(text + "3000,1,2\n"), "m.csv:" + std::to_string(line + 1) +
                                              ": expected 2 cells (t,y), got 3: a decimal comma? Numbers are read with '.', e.g. 0.5 and not 0,5");
}

}  // namespace
}  // namespace koopinv::app
