// The one CSV reader and number grammar of every tsp input, against cases
// worked by hand.
#include "io/csv_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace tsp {
namespace {

std::string error_of(const std::string& text, char delimiter = ',') {
  try {
    CsvReader csv(text, "f.csv", delimiter);
    csv.read_header();
    while (csv.next())
      for (std::size_t i = 0; i < csv.size(); ++i)
        csv.number(i, "x");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseNumber, TheGrammarOfEveryReader) {
  double v = 0;
  EXPECT_EQ(parse_number("1.5", v), NumberParse::Ok);
  EXPECT_EQ(v, 1.5);
  EXPECT_EQ(parse_number("+2", v), NumberParse::Ok);  // from_chars alone refuses this
  EXPECT_EQ(v, 2.0);
  EXPECT_EQ(parse_number("-3e-2", v), NumberParse::Ok);
  EXPECT_EQ(v, -0.03);
  EXPECT_EQ(parse_number("1e-400", v), NumberParse::Ok);  // underflow: the nearest double
  EXPECT_EQ(v, 0.0);
  EXPECT_EQ(parse_number("1e400", v), NumberParse::NotFinite);
  EXPECT_EQ(parse_number("nan", v), NumberParse::NotFinite);
  EXPECT_EQ(parse_number("inf", v), NumberParse::NotFinite);
  for (const char* bad : {"", "+", "++1", "+-1", "1,5", "1.2.3", "1e", "abc", " 1", "0x10"})
    EXPECT_EQ(parse_number(bad, v), NumberParse::Malformed) << "'" << bad << "'";
}

TEST(CsvReader, SkipsBomCommentsAndBlankLinesAndTrimsCells) {
  const std::string text =
      "\xEF\xBB\xBF# made by hand\r\n\r\nt , pe\r\n  # indented\n 1 ,\t2\n\n3,4,\n";
  CsvReader csv(text, "f.csv");
  EXPECT_EQ(csv.read_header(), (std::vector<std::string_view>{"t", "pe"}));
  EXPECT_EQ(csv.line(), 3u);
  ASSERT_TRUE(csv.next());
  EXPECT_EQ(csv.line(), 5u);
  EXPECT_EQ(csv.size(), 2u);
  EXPECT_EQ(csv.cell(0), "1");
  EXPECT_EQ(csv.cell(1), "2");
  EXPECT_EQ(csv.cell(7), "");  // past the last: empty
  ASSERT_TRUE(csv.next());
  EXPECT_EQ(csv.line(), 7u);
  EXPECT_EQ(csv.size(), 3u);  // a trailing comma makes an empty last cell
  EXPECT_EQ(csv.cell(2), "");
  EXPECT_FALSE(csv.next());
}

TEST(CsvReader, WhitespaceDelimitedCellsAreRunsOfBlanks) {
  CsvReader csv("1   2\t\t3 \n", "f.txt", ' ');
  ASSERT_TRUE(csv.next());
  EXPECT_EQ(csv.size(), 3u);
  EXPECT_EQ(csv.cell(2), "3");
}

TEST(CsvReader, ErrorsNameTheFileLineAndFieldNumber) {
  EXPECT_EQ(error_of(""), "f.csv: empty file; expected a header row");
  EXPECT_EQ(error_of("# only a comment\n"), "f.csv: empty file; expected a header row");
  // Field 3 of line 3, whatever the widths before it.
  EXPECT_EQ(error_of("a,b,c\n1,2,3\n10000,20000,x\n"),
            "f.csv:3:3: expected a number for x, got 'x'");
  EXPECT_EQ(error_of("a\n1\n\n\nnan\n"), "f.csv:5:1: expected a number for x, got 'nan'");
  EXPECT_EQ(error_of("a,b\n,1\n"), "f.csv:2:1: expected a number for x, got ''");
  const std::string wide(60, '9');
  EXPECT_EQ(error_of("a\n" + wide + "x\n"),
            "f.csv:2:1: expected a number for x, got '" + std::string(40, '9') + "...'");
}

TEST(CsvReader, NumberOrNanTakesAnEmptyCellAsAbsent) {
  CsvReader csv("a,b\n,2\n", "f.csv");
  csv.read_header();
  ASSERT_TRUE(csv.next());
  EXPECT_TRUE(std::isnan(csv.number_or_nan(0, "a")));
  EXPECT_EQ(csv.number_or_nan(1, "b"), 2.0);
}

TEST(CsvReader, LinesLeftBoundsTheRowsToCome) {
  CsvReader csv("h\n1\n2\n3", "f.csv");
  csv.read_header();
  EXPECT_EQ(csv.lines_left(), 3u);
  while (csv.next()) {
  }
  EXPECT_EQ(csv.lines_left(), 0u);
}

}  // namespace
}  // namespace tsp
