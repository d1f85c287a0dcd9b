#include "io/position_log_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <random>
#include <string>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "io/csv_writer.hpp"

namespace tsp {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr const char* kName = "log.csv";

// What a bad input was reported as; fails the test when nothing was thrown.
struct Failure {
  std::string what;
  std::size_t line = 0, col = 0;
};

Failure failure_of(std::string_view text, const ColumnMap& map = {}) {
  try {
    parse_position_log(text, kName, map);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kName);
    return {e.what(), e.line(), e.col()};
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return {};
}

// ---------------------------------------------------------------- good input

TEST(PositionLogReader, ReadsTheMinimalContract) {
  const PositionLog log = parse_position_log("t,pe,pn\n0,1.5,-2\n0.25,3,4\n", kName);
  EXPECT_EQ(log.path, kName);
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_EQ(log.rows[0].t, 0.0);
  EXPECT_EQ(log.rows[0].z, Vec2(1.5, -2.0));
  EXPECT_EQ(log.rows[1].t, 0.25);
  EXPECT_EQ(log.rows[1].z, Vec2(3.0, 4.0));
  EXPECT_TRUE(log.rows[0].has_position);
  EXPECT_FALSE(log.rows[0].has_noise);
  EXPECT_TRUE(std::isnan(log.rows[0].speed));
  EXPECT_EQ(log.line, (std::vector<std::size_t>{2, 3}));
  EXPECT_FALSE(log.has_speed);
  EXPECT_FALSE(log.has_noise);
  EXPECT_FALSE(log.has_truth());
  EXPECT_TRUE(log.up.empty());
}

TEST(PositionLogReader, AcceptsAliasesInAnyCase) {
  const PositionLog a = parse_position_log("Time, X ,Y\n1,2,3\n", kName);
  ASSERT_EQ(a.rows.size(), 1u);
  EXPECT_EQ(a.rows[0].t, 1.0);
  EXPECT_EQ(a.rows[0].z, Vec2(2.0, 3.0));

  // Columns in another order, the other aliases, and pu's alias.
  const PositionLog b = parse_position_log("NORTH,TimeStamp,East,Up\n3,1,2,7\n", kName);
  EXPECT_EQ(b.rows[0].t, 1.0);
  EXPECT_EQ(b.rows[0].z, Vec2(2.0, 3.0));
  EXPECT_EQ(b.up, std::vector<double>{7.0});

  const PositionLog c = parse_position_log("T,PE,PN,Z,SPEED\n1,2,3,4,5\n", kName);
  EXPECT_EQ(c.rows[0].z, Vec2(2.0, 3.0));
  EXPECT_EQ(c.up, std::vector<double>{4.0});
  EXPECT_TRUE(c.has_speed);
  EXPECT_EQ(c.rows[0].speed, 5.0);
}

TEST(PositionLogReader, MappedNamesReplaceTheDefaults) {
  ColumnMap map;
  map.t = "Zeit";
  map.pe = "rechts";
  map.pn = "hoch";
  const PositionLog log = parse_position_log("hoch,ZEIT,Rechts\n3,1,2\n", kName, map);
  EXPECT_EQ(log.rows[0].t, 1.0);
  EXPECT_EQ(log.rows[0].z, Vec2(2.0, 3.0));

  // With pe mapped, its default "x" is no longer pe.
  ColumnMap only_pe;
  only_pe.pe = "lon_m";
  const Failure f = failure_of("t,x,lon_m,y\n0,1,2,3\n", only_pe);
  EXPECT_THAT(f.what, StartsWith("log.csv:1:2: unknown column 'x' (column 2)"));
}

TEST(PositionLogReader, MappedNameWinsOverAnotherFieldsDefault) {
  // A log with its axes swapped: x is north, y is east.
  ColumnMap map;
  map.pe = "y";
  map.pn = "x";
  const PositionLog log = parse_position_log("t,x,y\n0,10,20\n", kName, map);
  EXPECT_EQ(log.rows[0].z, Vec2(20.0, 10.0));
}

TEST(PositionLogReader, MappingOptionalFields) {
  ColumnMap map;
  map.sigma = "std_m";
  map.speed = "v";
  map.truth_pe = "gt_e";
  map.truth_pn = "gt_n";
  const PositionLog log =
      parse_position_log("t,pe,pn,std_m,v,gt_e,gt_n\n0,1,2,3,4,5,6\n", kName, map);
  EXPECT_EQ(log.rows[0].R, Mat2::Identity() * 9.0);
  EXPECT_EQ(log.rows[0].speed, 4.0);
  ASSERT_TRUE(log.has_truth());
  EXPECT_EQ(log.truth[0], Vec2(5.0, 6.0));
}

TEST(PositionLogReader, IgnoreListSkipsNamedColumns) {
  ColumnMap map;
  map.ignore = {"Quality", "note"};
  const PositionLog log = parse_position_log("t,quality,pe,NOTE,pn\n0,bad,1,x y,2\n", kName, map);
  EXPECT_EQ(log.rows[0].z, Vec2(1.0, 2.0));
  // Without the list the same log is refused.
  EXPECT_THAT(failure_of("t,quality,pe,NOTE,pn\n0,bad,1,x y,2\n").what,
              StartsWith("log.csv:1:2: unknown column 'quality'"));
}

TEST(PositionLogReader, IgnoreListCanSkipAContractColumn) {
  ColumnMap map;
  map.ignore = {"speed"};
  const PositionLog log = parse_position_log("t,pe,pn,speed\n0,1,2,junk\n", kName, map);
  EXPECT_FALSE(log.has_speed);
  EXPECT_TRUE(std::isnan(log.rows[0].speed));
}

TEST(PositionLogReader, IgnoreUnknownSkipsEveryForeignColumn) {
  ColumnMap map;
  map.ignore_unknown = true;
  const PositionLog log = parse_position_log("a,t,b,pe,c,pn,\n?,0,?,1,?,2,\n", kName, map);
  EXPECT_EQ(log.rows[0].t, 0.0);
  EXPECT_EQ(log.rows[0].z, Vec2(1.0, 2.0));
  // Duplicates are still refused: skipping foreign columns does not pick one.
  EXPECT_THAT(failure_of("t,pe,pn,x\n0,1,2,3\n", map).what, HasSubstr("duplicate column"));
}

TEST(PositionLogReader, SigmaGivesAnIsotropicCovariancePerRow) {
  const PositionLog log = parse_position_log("t,pe,pn,sigma\n0,1,2,0.5\n1,1,2,\n2,1,2,3\n", kName);
  EXPECT_TRUE(log.has_noise);
  ASSERT_EQ(log.rows.size(), 3u);
  EXPECT_TRUE(log.rows[0].has_noise);
  EXPECT_EQ(log.rows[0].R, Mat2::Identity() * 0.25);
  EXPECT_FALSE(log.rows[1].has_noise);  // empty cell: no noise for this row
  EXPECT_EQ(log.rows[1].R, Mat2::Zero());
  EXPECT_TRUE(log.rows[2].has_noise);
  EXPECT_EQ(log.rows[2].R, Mat2::Identity() * 9.0);
}

TEST(PositionLogReader, CovarianceEntriesGiveAFullMatrixPerRow) {
  const PositionLog log =
      parse_position_log("t,pe,pn,r_nn,r_ee,r_en\n0,1,2,9,4,-1.5\n1,1,2,,,\n", kName);
  EXPECT_TRUE(log.has_noise);
  Mat2 expected;
  expected << 4.0, -1.5, -1.5, 9.0;
  EXPECT_TRUE(log.rows[0].has_noise);
  EXPECT_EQ(log.rows[0].R, expected);
  EXPECT_FALSE(log.rows[1].has_noise);
}

TEST(PositionLogReader, TruthIsKeptPerRowWithNaNWhereEmpty) {
  const PositionLog log =
      parse_position_log("t,pe,pn,truth_pe,truth_pn\n0,1,2,1.1,2.1\n1,1,2,,\n", kName);
  ASSERT_TRUE(log.has_truth());
  ASSERT_EQ(log.truth.size(), 2u);
  EXPECT_EQ(log.truth[0], Vec2(1.1, 2.1));
  EXPECT_TRUE(std::isnan(log.truth[1].x()));
  EXPECT_TRUE(std::isnan(log.truth[1].y()));
}

TEST(PositionLogReader, EmptyPositionMakesAGapRow) {
  const PositionLog log =
      parse_position_log("t,pe,pn,pu,speed\n0,1,2,3,4\n1, , ,,\n2,5,6,7,\n", kName);
  ASSERT_EQ(log.rows.size(), 3u);
  EXPECT_TRUE(log.rows[0].has_position);
  EXPECT_FALSE(log.rows[1].has_position);
  EXPECT_EQ(log.rows[1].z, Vec2::Zero());
  EXPECT_EQ(log.rows[1].t, 1.0);
  EXPECT_TRUE(std::isnan(log.rows[1].speed));
  ASSERT_EQ(log.up.size(), 3u);
  EXPECT_EQ(log.up[0], 3.0);
  EXPECT_TRUE(std::isnan(log.up[1]));
  EXPECT_EQ(log.up[2], 7.0);
  EXPECT_TRUE(log.rows[2].has_position);
  EXPECT_EQ(log.rows[2].z, Vec2(5.0, 6.0));
}

TEST(PositionLogReader, SkipsCommentsBlankLinesCrlfAndBom) {
  const std::string text =
      "\xEF\xBB\xBF# made by hand\r\n"
      "\r\n"
      "   # indented comment\r\n"
      " t , pe , pn \r\n"
      "0,1,2\r\n"
      "  \t \r\n"
      "# between rows\r\n"
      " 1 ,\t3 , 4 \r\n"
      "2,5,6";  // no final newline
  const PositionLog log = parse_position_log(text, kName);
  ASSERT_EQ(log.rows.size(), 3u);
  EXPECT_EQ(log.line, (std::vector<std::size_t>{5, 8, 9}));
  EXPECT_EQ(log.rows[1].t, 1.0);
  EXPECT_EQ(log.rows[1].z, Vec2(3.0, 4.0));
  EXPECT_EQ(log.rows[2].z, Vec2(5.0, 6.0));
}

TEST(PositionLogReader, AcceptsCommonNumberSpellings) {
  const PositionLog log =
      parse_position_log("t,pe,pn\n1,-2.5,+3\n1e3,.5,-0.25E1\n1001,5.,1e-400\n", kName);
  EXPECT_EQ(log.rows[0].z, Vec2(-2.5, 3.0));
  EXPECT_EQ(log.rows[1].t, 1000.0);
  EXPECT_EQ(log.rows[1].z, Vec2(0.5, -2.5));
  EXPECT_EQ(log.rows[2].z.x(), 5.0);
  EXPECT_EQ(log.rows[2].z.y(), 0.0);  // underflows to zero: finite, accepted
}

TEST(PositionLogReader, ReadsAFileAndNamesItInMessages) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("tsp_reader_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / "flight.csv").string();
  write_file_atomically(path, "t,pe,pn\n0,1,2\n1,3,4\n");
  const PositionLog log = read_position_log(path);
  EXPECT_EQ(log.path, path);
  EXPECT_EQ(log.rows.size(), 2u);
  write_file_atomically(path, "t,pe,pn\n0,1,2\n1,3\n");
  try {
    read_position_log(path);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":3: expected 3 fields, found 2");
  }
  std::filesystem::remove_all(dir);
}

// ----------------------------------------------------------------- bad input

TEST(PositionLogReaderErrors, MissingRequiredColumn) {
  const Failure f = failure_of("# comment\nt,pe\n0,1\n");
  EXPECT_EQ(f.what, "log.csv:2: missing column 'pn' (or y, north); header is: t,pe");
  EXPECT_EQ(f.line, 2u);
  EXPECT_EQ(failure_of("pe,pn\n1,2\n").what,
            "log.csv:1: missing column 't' (or time, timestamp); header is: pe,pn");
  EXPECT_THAT(failure_of("t,y\n1,2\n").what, HasSubstr("missing column 'pe' (or x, east)"));
}

TEST(PositionLogReaderErrors, MissingMappedColumn) {
  ColumnMap map;
  map.t = "Zeit";
  map.ignore_unknown = true;
  EXPECT_EQ(failure_of("t,pe,pn\n0,1,2\n", map).what,
            "log.csv:1: missing column 'Zeit' (mapped to t); header is: t,pe,pn");
}

TEST(PositionLogReaderErrors, UnknownColumn) {
  const Failure f = failure_of("t,pe,pn,foo,speed\n0,1,2,3,4\n");
  EXPECT_EQ(f.what,
            "log.csv:1:4: unknown column 'foo' (column 4); expected one of t, pe, pn, pu, speed, "
            "sigma, r_ee, r_en, r_nn, truth_pe, truth_pn, lat, lon, alt or their aliases; map it "
            "with "
            "--col-<field> or skip it with --ignore-column");
  EXPECT_EQ(f.line, 1u);
  EXPECT_EQ(f.col, 4u);
  EXPECT_THAT(failure_of("t,pe,pn,\n0,1,2,\n").what,
              StartsWith("log.csv:1:4: empty column name (column 4)"));
}

TEST(PositionLogReaderErrors, DuplicateColumnNamesBoth) {
  EXPECT_THAT(failure_of("t,x,pn,pe\n0,1,2,3\n").what,
              StartsWith("log.csv:1:4: duplicate column: 'x' (column 2) and 'pe' (column 4) "
                         "both give pe"));
  EXPECT_THAT(failure_of("# c\nt,pe,pn,T\n0,1,2,3\n").what,
              StartsWith("log.csv:2:4: duplicate column: 't' (column 1) and 'T' (column 4) "
                         "both give t"));
}

TEST(PositionLogReaderErrors, OneFieldMappedTwice) {
  ColumnMap map;
  map.pe = "p";
  map.pn = "P";
  EXPECT_THAT(failure_of("t,p\n0,1\n", map).what,
              StartsWith("log.csv:1:2: column 'p' (column 2) is mapped to both pe and pn"));
}

TEST(PositionLogReaderErrors, ColumnsThatGoTogether) {
  EXPECT_THAT(failure_of("t,pe,pn,r_ee,r_nn\n0,1,2,3,4\n").what,
              StartsWith("log.csv:1: columns r_ee, r_en, r_nn go together; found r_ee, r_nn but "
                         "not r_en"));
  EXPECT_THAT(failure_of("t,pe,pn,truth_pn\n0,1,2,3\n").what,
              StartsWith("log.csv:1:4: truth_pn (column 4) needs truth_pe too"));
  EXPECT_THAT(failure_of("t,pe,pn,sigma,r_ee,r_en,r_nn\n0,1,2,1,1,0,1\n").what,
              AllOf(StartsWith("log.csv:1:4: both sigma (column 4) and r_ee,r_en,r_nn"),
                    HasSubstr("ambiguous")));
}

TEST(PositionLogReaderErrors, WrongFieldCount) {
  const Failure few = failure_of("t,pe,pn,speed,sigma\n0,1,2,3,4\n1,1,2,3\n");
  EXPECT_EQ(few.what, "log.csv:3: expected 5 fields, found 4");
  EXPECT_EQ(few.line, 3u);
  EXPECT_EQ(failure_of("t,pe,pn\n0,1,2,\n").what, "log.csv:2: expected 3 fields, found 4");
  EXPECT_EQ(failure_of("t,pe,pn\n0,1,2\n# c\n\n1,2,3,4,5,6\n").what,
            "log.csv:5: expected 3 fields, found 6");
}

TEST(PositionLogReaderErrors, MalformedNumber) {
  const Failure f = failure_of("t,pe,pn\n0,1,2\n1,abc,2\n");
  EXPECT_EQ(f.what,
            "log.csv:3:2: malformed number 'abc' in column 'pe'; expected a decimal number");
  EXPECT_EQ(f.line, 3u);
  EXPECT_EQ(f.col, 2u);
  // The column is named as the header spells it, with the field beside it.
  EXPECT_EQ(failure_of("time,x,y\n0,1,2y\n").what,
            "log.csv:2:3: malformed number '2y' in column 'y' (pn); expected a decimal number");
  for (const char* bad :
       {"1.5x", "--1", "+-1", "+", "-", "1e", "0x10", "1 2", "1..2", "e5", "'3'"}) {
    const std::string text = std::string("t,pe,pn\n0,1,") + bad + "\n";
    EXPECT_THAT(failure_of(text).what,
                StartsWith(std::string("log.csv:2:3: malformed number '") + bad + "'"))
        << bad;
  }
  EXPECT_EQ(failure_of("t,pe,pn,sigma\n0,1,2,x\n").what,
            "log.csv:2:4: malformed number 'x' in column 'sigma'; expected a decimal number");
}

TEST(PositionLogReaderErrors, NaNAndInfinityAreRefused) {
  EXPECT_EQ(failure_of("t,pe,pn\n0,1,nan\n").what,
            "log.csv:2:3: 'nan' in column 'pn' is not a finite number; expected a decimal number");
  for (const char* bad : {"inf", "-inf", "+inf", "NaN", "INFINITY", "1e400", "-1e999"}) {
    const std::string text = std::string("t,pe,pn\n0,") + bad + ",1\n";
    const Failure f = failure_of(text);
    EXPECT_THAT(f.what, StartsWith(std::string("log.csv:2:2: '") + bad + "'")) << bad;
    EXPECT_THAT(f.what, HasSubstr("is not a finite number")) << bad;
  }
  EXPECT_THAT(failure_of("t,pe,pn,speed\n0,1,2,inf\n").what,
              StartsWith("log.csv:2:4: 'inf' in column 'speed' is not a finite number"));
  EXPECT_THAT(failure_of("t,pe,pn\nnan,1,2\n").what,
              StartsWith("log.csv:2:1: 'nan' in column 't' is not a finite number"));
}

TEST(PositionLogReaderErrors, EmptyFile) {
  const std::string expected = "log.csv: empty file; expected a header row with t,pe,pn";
  EXPECT_EQ(failure_of("").what, expected);
  EXPECT_EQ(failure_of("\xEF\xBB\xBF").what, expected);
  EXPECT_EQ(failure_of("# only a comment\n\n   \r\n  # another\n").what, expected);
}

TEST(PositionLogReaderErrors, HeaderOnly) {
  EXPECT_EQ(failure_of("t,pe,pn\n").what, "log.csv: no data rows after the header (line 1)");
  EXPECT_EQ(failure_of("# c\n\nt,pe,pn\r\n\r\n# the end\n").what,
            "log.csv: no data rows after the header (line 3)");
}

TEST(PositionLogReaderErrors, TimestampsRepeat) {
  const Failure f = failure_of("t,pe,pn\n0,1,2\n3.2,1,2\n# c\n3.2,1,2\n");
  EXPECT_EQ(f.what,
            "log.csv:5:1: time 3.2 repeats the previous row's time 3.2 (line 3); timestamps "
            "must strictly increase");
  EXPECT_EQ(f.line, 5u);
  EXPECT_EQ(f.col, 1u);
}

TEST(PositionLogReaderErrors, TimestampsGoBackwards) {
  EXPECT_EQ(failure_of("pe,pn,t\n1,2,3.2\n1,2,3.1\n").what,
            "log.csv:3:3: time 3.1 goes backwards from the previous row's time 3.2 (line 2); "
            "timestamps must strictly increase");
  // Gap rows count: their time orders the log too.
  EXPECT_THAT(failure_of("t,pe,pn\n0,1,2\n5,,\n4,1,2\n").what,
              StartsWith("log.csv:4:1: time 4 goes backwards from the previous row's time 5 "
                         "(line 3)"));
}

TEST(PositionLogReaderErrors, MissingFile) {
  const std::string path = "/nonexistent-tsp-folder/flight.csv";
  try {
    read_position_log(path);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": no such file");
    EXPECT_EQ(e.file(), path);
  }
  const std::string folder = std::filesystem::temp_directory_path().string();
  try {
    read_position_log(folder);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith(folder + ": is a folder"));
  }
}

TEST(PositionLogReaderErrors, CovarianceNotPositiveDefinite) {
  const Failure f = failure_of("t,pe,pn,r_ee,r_en,r_nn\n0,1,2,1,0,1\n1,1,2,1,2,1\n");
  EXPECT_THAT(f.what,
              StartsWith("log.csv:3:4: covariance r_ee,r_en,r_nn is not positive definite"));
  // A positive determinant is not enough: both diagonal entries negative.
  EXPECT_THAT(failure_of("t,pe,pn,r_ee,r_en,r_nn\n0,1,2,-1,0,-1\n").what,
              StartsWith("log.csv:2:4: covariance r_ee,r_en,r_nn is not positive definite"));
  // Singular (a line, not an ellipse).
  EXPECT_THAT(failure_of("t,pe,pn,r_ee,r_en,r_nn\n0,1,2,1,1,1\n").what,
              HasSubstr("not positive definite"));
  EXPECT_THAT(failure_of("t,pe,pn,r_ee,r_en,r_nn\n0,1,2,1,,1\n").what,
              StartsWith("log.csv:2:4: r_ee, r_en, r_nn must be all given or all empty"));
}

TEST(PositionLogReaderErrors, SigmaMustBePositive) {
  EXPECT_THAT(failure_of("t,pe,pn,sigma\n0,1,2,-0.5\n").what,
              StartsWith("log.csv:2:4: sigma -0.5 must be positive"));
  EXPECT_THAT(failure_of("t,pe,pn,sigma\n0,1,2,0\n").what,
              StartsWith("log.csv:2:4: sigma 0 must be positive"));
}

TEST(PositionLogReaderErrors, EmptyCellsThatMustNotBe) {
  EXPECT_THAT(failure_of("t,pe,pn\n0,,2\n").what,
              StartsWith("log.csv:2:2: pe is empty but pn is not"));
  EXPECT_THAT(failure_of("t,pe,pn\n0,1, \n").what,
              StartsWith("log.csv:2:3: pn is empty but pe is not"));
  EXPECT_THAT(failure_of("t,pe,pn\n0,1,2\n ,1,2\n").what,
              StartsWith("log.csv:3:1: empty time in column 't'"));
}

// --------------------------------------------------- a large log, in halves

// A log of `rows` rows over several MB, read in two halves at once: with
// comments and blank lines in the first half, so that a second half
// counting its lines wrong shows. `edit(i, row)` may change row i's text.
std::string large_log(std::size_t rows,
                      const std::function<void(std::size_t, std::string&)>& edit) {
  std::string text = "# a large log\nt,pe,pn,truth_pe,truth_pn\n";
  for (std::size_t i = 0; i < rows; ++i) {
    if (i % 1000 == 10) text += "# a comment\n\n";
    std::string row = std::to_string(i) + ".5," + std::to_string(i % 977) + ".25,-" +
                      std::to_string(i % 613) + ".75,1.5,2.5";
    edit(i, row);
    text += row + "\n";
  }
  return text;
}

// The file line of row i in large_log(): two lines of header, two more for
// every comment before it.
std::size_t line_of_row(std::size_t i) {
  return 3 + i + 2 * ((i + 990) / 1000);
}

TEST(PositionLogReaderLarge, ReadsBothHalvesWithTheirLineNumbers) {
  constexpr std::size_t kRows = 150000;  // ~5 MB: above the size read in halves
  const std::string text = large_log(kRows, [](std::size_t, std::string&) {});
  ASSERT_GT(text.size(), 4u << 20);
  const PositionLog log = parse_position_log(text, kName);
  ASSERT_EQ(log.rows.size(), kRows);
  ASSERT_EQ(log.truth.size(), kRows);
  for (std::size_t i = 0; i < kRows; i += 7) {
    ASSERT_EQ(log.rows[i].t, static_cast<double>(i) + 0.5) << i;
    ASSERT_EQ(log.rows[i].z.x(), static_cast<double>(i % 977) + 0.25) << i;
    ASSERT_EQ(log.rows[i].z.y(), -(static_cast<double>(i % 613) + 0.75)) << i;
    ASSERT_EQ(log.line[i], line_of_row(i)) << i;
  }
}

// An error anywhere, and where the halves meet (somewhere near the middle
// row: every row around it is tried), is the one a reading in one pass
// gives: the first in the file, at its line.
TEST(PositionLogReaderLarge, ReportsTheFirstErrorAtItsLineWhereverItIs) {
  constexpr std::size_t kRows = 150000;
  const std::size_t mid = kRows / 2;
  for (std::size_t bad = mid - 40; bad <= mid + 40; bad += 4) {
    // Row `bad` repeats the time of the row before.
    const Failure f = failure_of(large_log(kRows, [&](std::size_t i, std::string& row) {
      if (i == bad) row = std::to_string(i - 1) + ".5,1,2,3,4";
    }));
    ASSERT_EQ(f.line, line_of_row(bad)) << "row " << bad;
    EXPECT_THAT(f.what, HasSubstr("repeats the previous row's time " + std::to_string(bad - 1) +
                                  ".5 (line " + std::to_string(line_of_row(bad - 1)) + ")"));
  }
  // Two errors, one in each half: the first is reported.
  const Failure first = failure_of(large_log(kRows, [&](std::size_t i, std::string& row) {
    if (i == 1000 || i == kRows - 5) row += ",9";
  }));
  EXPECT_EQ(first.line, line_of_row(1000));
  EXPECT_THAT(first.what, HasSubstr("expected 5 fields, found 6"));
  // One late in the second half alone.
  const Failure late = failure_of(large_log(kRows, [&](std::size_t i, std::string& row) {
    if (i == kRows - 5) row = std::to_string(i) + ".5,abc,2,3,4";
  }));
  EXPECT_EQ(late.line, line_of_row(kRows - 5));
  EXPECT_EQ(late.col, 2u);
  EXPECT_THAT(late.what, HasSubstr("malformed number 'abc'"));
}

// ------------------------------------------------------------------- speed

// Not a timed test: prints the parse rate, and checks the values survive a
// CsvWriter::exact -> reader round trip bit for bit.
TEST(PositionLogReaderSpeed, ParsesALargeLogAndPrintsTheRate) {
  constexpr std::size_t kRows = 200000;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-5000.0, 5000.0);
  std::vector<double> pe(kRows), pn(kRows);
  CsvWriter w(kRows * 80);
  w.header("t,pe,pn,pu,speed,sigma");
  for (std::size_t i = 0; i < kRows; ++i) {
    pe[i] = pos(rng);
    pn[i] = pos(rng);
    w.fixed(static_cast<double>(i) * 0.04, 3);
    w.exact(pe[i]);
    w.exact(pn[i]);
    w.fixed(100.0 + pe[i] * 1e-3, 3);
    w.fixed(12.5, 2);
    w.fixed(1.5, 1);
    w.end_row();
  }
  const auto start = std::chrono::steady_clock::now();
  const PositionLog log = parse_position_log(w.str(), kName);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(log.rows.size(), kRows);
  for (std::size_t i = 0; i < kRows; i += 997) {
    EXPECT_EQ(log.rows[i].z.x(), pe[i]);
    EXPECT_EQ(log.rows[i].z.y(), pn[i]);
    EXPECT_EQ(log.line[i], i + 2);
  }
  EXPECT_EQ(log.rows.back().R, Mat2::Identity() * 2.25);
  std::cout << "[ speed    ] parsed " << kRows * 6 << " fields (" << w.size() / 1000000.0
            << " MB) in " << seconds * 1e3 << " ms: " << kRows * 6 / seconds / 1e6
            << " M fields/s\n";
}

}  // namespace
}  // namespace tsp
