// The text formats of issue 13 against files written here with known
// values: every delimiter and quoted header names, EuRoC ground truth exact
// to its nanosecond steps, each --time-scale and the refusals of auto, the
// time window, and the real EuRoC file of ../shared/data/real (skipped when
// absent).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/test_paths.hpp"
#include "core/error.hpp"
#include "io/csv_reader.hpp"
#include "io/log_formats.hpp"
#include "io/log_times.hpp"

namespace tsp {
namespace {

// What parse_log throws, as the one line a tool prints; "" when it reads.
template <typename Error = InputError>
std::string error_of(const std::string& text, const std::string& name,
                     const LogReadOptions& options = {}) {
  try {
    parse_log(text, name, options);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

LogReadOptions with_scale(const std::string& scale) {
  LogReadOptions o;
  o.time.scale = scale;
  return o;
}

// ------------------------------------------------------------ delimiters

// One log, t pe pn pu, with a gap row, in each delimiter.
const double kT[] = {0.5, 1.0, 1.5};
const double kPe[] = {10.25, NAN, -3.5};
const double kPn[] = {-2.0, NAN, 7.125};

void expect_the_three_rows(const PositionLog& log, const std::string& what) {
  ASSERT_EQ(log.rows.size(), 3u) << what;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(log.rows[i].t, kT[i]) << what;
    EXPECT_EQ(log.rows[i].has_position, i != 1) << what;
    if (i != 1) {
      EXPECT_EQ(log.rows[i].z, Vec2(kPe[i], kPn[i])) << what;
    }
  }
  EXPECT_EQ(log.line, (std::vector<std::size_t>{2, 3, 4})) << what;
}

TEST(Delimiters, EachIsDetectedFromTheHeaderAndRows) {
  const std::string tab = "t\tpe\tpn\n0.5\t10.25\t-2.0\n1.0\t\t\n1.5\t-3.5\t7.125\n";
  const std::string semicolon = "t;pe;pn\n0.5;10.25;-2.0\n1.0;;\n1.5;-3.5;7.125\n";
  const std::string comma = "t,pe,pn\n0.5,10.25,-2.0\n1.0,,\n1.5,-3.5,7.125\n";
  EXPECT_EQ(detect_delimiter(tab), '\t');
  EXPECT_EQ(detect_delimiter(semicolon), ';');
  EXPECT_EQ(detect_delimiter(comma), ',');
  expect_the_three_rows(parse_log(tab, "l.tsv"), "tab");
  expect_the_three_rows(parse_log(semicolon, "l.csv"), "semicolon");
  expect_the_three_rows(parse_log(comma, "l.csv"), "comma");
  // Named instead of detected: the same rows.
  LogReadOptions o;
  o.delimiter = "tab";
  expect_the_three_rows(parse_log(tab, "l.tsv", o), "tab named");
  o.delimiter = "semicolon";
  expect_the_three_rows(parse_log(semicolon, "l.csv", o), "semicolon named");
}

TEST(Delimiters, WhitespaceIsRunsOfBlanksAndHasNoGapRows) {
  const std::string spaced = "# a comment\nt   pe  pn\n0.5 10.25\t-2.0\n1.5  -3.5   7.125\n";
  EXPECT_EQ(detect_delimiter(spaced), ' ');
  const PositionLog log = parse_log(spaced, "l.txt");
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_EQ(log.rows[0].z, Vec2(10.25, -2.0));
  EXPECT_EQ(log.rows[1].t, 1.5);
  EXPECT_EQ(log.rows[1].z, Vec2(-3.5, 7.125));
  EXPECT_EQ(log.line, (std::vector<std::size_t>{3, 4}));
}

TEST(Delimiters, SemicolonsWithDecimalCommasAreSemicolons) {
  // Three commas a row but none in the header: the header decides.
  EXPECT_EQ(detect_delimiter("t;pe;pn\n0,5;1,25;2\n"), ';');
  EXPECT_EQ(error_of("t;pe;pn\n0,5;1,25;2\n", "eu.csv"),
            "eu.csv:2:1: malformed number '0,5' in column 't'; expected a decimal number");
}

TEST(Delimiters, AHeaderAsOftenInEveryRowWinsOverOneThatIsNot) {
  // Commas inside the names, tabs between them: tab.
  EXPECT_EQ(detect_delimiter("t\tpe\tpn,x\n1\t2\t3\n"), '\t');
  // A row that disagrees with the header is the reader's error, in the header's delimiter.
  EXPECT_EQ(detect_delimiter("t,pe,pn\n1,2\n"), ',');
  EXPECT_EQ(error_of("t,pe,pn\n1,2\n", "l.csv"), "l.csv:2: expected 3 fields, found 2");
  EXPECT_EQ(detect_delimiter("t\n1\n"), ',');
}

TEST(Delimiters, QuotedHeaderNamesAreReadWithoutTheirQuotes) {
  const std::string quoted = "\"t\",\"pe\",\"pn\",\"pu\"\n0.5,10.25,-2.0,3\n1.5,-3.5,7.125,4\n";
  const PositionLog log = parse_log(quoted, "q.csv");
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_EQ(log.rows[1].z, Vec2(-3.5, 7.125));
  EXPECT_EQ(log.up, (std::vector<double>{3, 4}));
  // Quoted and tab separated, mapped by its name without quotes.
  LogReadOptions o;
  o.columns.t = "time [s]";
  const PositionLog mapped = parse_log("\"time [s]\"\t\"x\"\t\"y\"\n2\t1\t0\n", "q.tsv", o);
  ASSERT_EQ(mapped.rows.size(), 1u);
  EXPECT_EQ(mapped.rows[0].t, 2.0);
  EXPECT_EQ(mapped.rows[0].z, Vec2(1, 0));
}

TEST(Delimiters, TheWrongOneNamedIsTheOldErrorAndAnUnknownNameIsRefused) {
  LogReadOptions o;
  o.delimiter = "comma";
  EXPECT_EQ(error_of("t\tpe\tpn\n0\t1\t2\n", "l.tsv", o)
                .rfind("l.tsv:1:1: unknown column 't\tpe\tpn'", 0),
            0u);
  o.delimiter = "pipe";
  EXPECT_EQ(error_of<ConfigError>("t|pe|pn\n0|1|2\n", "l.txt", o),
            "delimiter: expected one of auto, comma, tab, semicolon, space, got 'pipe'");
  EXPECT_EQ(delimiter_char("space"), ' ');
  EXPECT_STREQ(delimiter_name('\t'), "tab");
}

// ------------------------------------------------------------------ EuRoC

const char* kEurocHeader =
    "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],"
    "q_RS_z []\n";
constexpr std::int64_t kEpochNs = 1403715524907143168;  // V1_02's first time
constexpr std::int64_t kStepNs = 5000000;               // 200 Hz

// n rows 5 ms apart from kEpochNs, x = i, y = -i / 4, z = 1 + i / 8.
std::string euroc_text(std::size_t n) {
  std::string s = kEurocHeader;
  for (std::size_t i = 0; i < n; ++i) {
    std::ostringstream row;
    row << kEpochNs + static_cast<std::int64_t>(i) * kStepNs << "," << i << ","
        << -static_cast<double>(i) / 4 << "," << 1 + static_cast<double>(i) / 8 << ",1,0,0,0\n";
    s += row.str();
  }
  return s;
}

TEST(Euroc, IsRecognisedByItsHeaderAndReadAsPositions) {
  const PositionLog log = parse_log(euroc_text(3), "gt.csv");
  ASSERT_EQ(log.rows.size(), 3u);
  EXPECT_EQ(log.rows[2].z, Vec2(2, -0.5));
  EXPECT_EQ(log.up, (std::vector<double>{1, 1.125, 1.25}));
  EXPECT_EQ(log.line, (std::vector<std::size_t>{2, 3, 4}));
  ASSERT_FALSE(log.notes.empty());
  EXPECT_NE(log.notes.back().find("EuRoC ground truth"), std::string::npos);
  // The real file's header says "#timestamp," without its unit: the same.
  EXPECT_EQ(parse_log("#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m]\n5, 1, 2, 3\n", "g.csv")
                .rows[0]
                .t,
            5e-9);
}

TEST(Euroc, TimesAreExactToTheNanosecondBeforeTheOneRounding) {
  const std::size_t n = 2000;
  const PositionLog log = parse_log(euroc_text(n), "gt.csv");
  ASSERT_EQ(log.rows.size(), n);
  const double ulp = std::nextafter(1403715524.0, 2e9) - 1403715524.0;  // 2.4e-7 s
  for (std::size_t i = 0; i < n; ++i) {
    // Independently: the exact time in long double (64 bits hold 19 digits).
    const long double exact =
        static_cast<long double>(kEpochNs + static_cast<std::int64_t>(i) * kStepNs) / 1e9L;
    const long double error = static_cast<long double>(log.rows[i].t) - exact;
    // Rounded once: within half a double's step (a parsed double scaled
    // by 1e-9 is off by up to a whole one).
    ASSERT_LE(std::abs(static_cast<double>(error)), 0.5 * ulp * (1 + 1e-9)) << "row " << i;
    if (i > 0) {
      ASSERT_NEAR(log.rows[i].t - log.rows[i - 1].t, 0.005, ulp) << "row " << i;
      ASSERT_GT(log.rows[i].t, log.rows[i - 1].t);
    }
  }
  // No drift over the 10 s: the last is 1999 steps from the first.
  EXPECT_NEAR(log.rows[n - 1].t - log.rows[0].t, 1999 * 0.005, ulp);
}

TEST(Euroc, BadHeadersAndRowsAreOneLineErrors) {
  EXPECT_EQ(error_of("#timestamp [ns],p_RS_R_x [m],q_RS_w []\n1,2,3\n", "gt.csv"),
            "gt.csv:1: EuRoC header lacks p_RS_R_y, p_RS_R_z; expected #timestamp [ns], "
            "p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], ...");
  const std::string header = "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m]\n";
  EXPECT_EQ(error_of(header + "1.4e18,1,2,3\n", "gt.csv"),
            "gt.csv:2:1: expected a whole number of nanoseconds for #timestamp, got '1.4e18'");
  EXPECT_EQ(error_of(header + "10,1,2,3\n10,1,2,3\n", "gt.csv"),
            "gt.csv:3:1: time repeats the previous row's; timestamps must strictly increase");
  EXPECT_EQ(error_of(header + "10,1,2\n", "gt.csv"),
            "gt.csv:2: expected 4 fields (as the header), found 3");
  EXPECT_EQ(error_of(header + "10,1,y,3\n", "gt.csv"),
            "gt.csv:2:3: expected a number for p_RS_R_y, got 'y'");
  EXPECT_EQ(error_of(header, "gt.csv"), "gt.csv: no rows after the EuRoC header (line 1)");
  // 1 ns apart at 1.4e9 s: one double, which the tools could not order.
  EXPECT_EQ(error_of(header + "1403715524907143168,1,2,3\n1403715524907143169,1,2,3\n", "gt.csv"),
            "gt.csv:3:1: time does not increase once in seconds (a step below the 2.4e-7 s a "
            "double resolves at an epoch of 1.4e9 s)");
}

// Found by fuzzing (tests/fuzz/corpus/position_log/empty): --format euroc
// on an empty file threw std::out_of_range from the header's substr.
TEST(Euroc, AnEmptyFileNamedEurocIsAnInputError) {
  LogReadOptions euroc;
  euroc.format = "euroc";
  for (const char* text : {"", "\n \r\n\t\n", "\xEF\xBB\xBF"})
    EXPECT_EQ(error_of(text, "gt.csv", euroc),
              "gt.csv: empty: expected the EuRoC header #timestamp [ns], p_RS_R_x [m], ... and "
              "rows");
}

TEST(Euroc, ItsNanosecondsTakeAutoOrNsAndRefuseAnotherScale) {
  EXPECT_EQ(parse_log(euroc_text(2), "gt.csv", with_scale("ns")).rows.size(), 2u);
  EXPECT_EQ(error_of<ConfigError>(euroc_text(2), "gt.csv", with_scale("s")),
            "time-scale: EuRoC times are nanoseconds by the format; got 's' (leave it auto, or "
            "say ns)");
}

TEST(Euroc, TheRealGroundTruthReadsWithItsOwnSteps) {
  const std::string path = std::string(TSP_REAL_DATA_DIR) + "/euroc/V102_groundtruth.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  const PositionLog log = read_log(path);
  // Independently: the file's lines, their integer times and x.
  std::ifstream in(path);
  std::string line;
  std::vector<std::int64_t> ns;
  std::vector<double> x;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    ns.push_back(std::stoll(line.substr(0, line.find(','))));
    x.push_back(std::stod(line.substr(line.find(',') + 1)));
  }
  ASSERT_EQ(log.rows.size(), ns.size());
  ASSERT_GT(ns.size(), 16000u);
  const double ulp = std::nextafter(1403715524.0, 2e9) - 1403715524.0;
  for (std::size_t i = 1; i < ns.size(); ++i) {
    // Its steps are not all 5 ms (4999936 ns: the stamps went through a
    // double once); each is kept to one double's step.
    ASSERT_NEAR(log.rows[i].t - log.rows[i - 1].t, static_cast<double>(ns[i] - ns[i - 1]) * 1e-9,
                ulp)
        << "row " << i;
    ASSERT_EQ(log.rows[i].z.x(), x[i]);
  }
}

// ------------------------------------------------------------- time scale

// t,pe,pn with the times given, 1 m east a row.
std::string csv_with_times(const std::vector<std::string>& times) {
  std::string s = "t,pe,pn\n";
  for (std::size_t i = 0; i < times.size(); ++i)
    s += times[i] + "," + std::to_string(i) + ",0\n";
  return s;
}

TEST(TimeScale, EachUnitIsReadAsSeconds) {
  const std::string ms = csv_with_times({"1000", "1005", "1010"});
  const std::vector<double> in_s = {1.0, 1.005, 1.01};
  const PositionLog a = parse_log(ms, "ms.csv", with_scale("ms"));
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(a.rows[i].t, in_s[i]);
  const PositionLog b =
      parse_log(csv_with_times({"1000000", "1005000", "1010000"}), "us.csv", with_scale("us"));
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(b.rows[i].t, in_s[i]);
  const PositionLog c = parse_log(csv_with_times({"1000000000", "1005000000", "1010000000"}),
                                  "ns.csv", with_scale("ns"));
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(c.rows[i].t, in_s[i]);
  // A fraction of a unit: 2.5 ms.
  EXPECT_EQ(parse_log(csv_with_times({"2.5", "3"}), "ms.csv", with_scale("ms")).rows[0].t, 0.0025);
  // Seconds said: as written, even where auto would doubt.
  const PositionLog s = parse_log(csv_with_times({"1403715524907143168", "1403715524912143104"}),
                                  "s.csv", with_scale("s"));
  EXPECT_EQ(s.rows[0].t, 1403715524907143168.0);
  EXPECT_NE(a.notes.back().find("milliseconds"), std::string::npos);
}

TEST(TimeScale, NanosecondEpochsInACsvAreExactToTheStep) {
  std::vector<std::string> times;
  for (std::int64_t i = 0; i < 400; ++i)
    times.push_back(std::to_string(kEpochNs + i * kStepNs));
  const PositionLog log = parse_log(csv_with_times(times), "ns.csv", with_scale("ns"));
  const double ulp = std::nextafter(1403715524.0, 2e9) - 1403715524.0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const long double exact = static_cast<long double>(std::stoll(times[i])) / 1e9L;
    ASSERT_LE(std::abs(static_cast<double>(static_cast<long double>(log.rows[i].t) - exact)),
              0.5 * ulp * (1 + 1e-9))
        << i;
  }
}

TEST(TimeScale, TumTakesTheScaleToo) {
  const std::string tum =
      "1403715524907143168 1 2 3 0 0 0 1\n1403715524912143168 1.5 2 3 0 0 0 1\n";
  const PositionLog log = parse_log(tum, "v.txt", with_scale("ns"));
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_NEAR(log.rows[1].t - log.rows[0].t, 0.005, 2.4e-7);
  EXPECT_NEAR(log.rows[0].t, 1403715524.907143168, 1.2e-7);
  EXPECT_EQ(error_of(tum, "v.txt"),
            "v.txt:1:1: times look like nanoseconds (1.4e18, median step 5e6); say --time-scale "
            "ns (or s to read them as seconds)");
}

TEST(TimeScale, AutoRefusesEpochsOfSmallerUnitsWithAHint) {
  // ns, us, ms epochs of a 200 Hz log: each its one line.
  EXPECT_EQ(error_of(csv_with_times(
                         {"1403715524907143168", "1403715524912143168", "1403715524917143168"}),
                     "log.csv"),
            "log.csv:2:1: times look like nanoseconds (1.4e18, median step 5e6); say "
            "--time-scale ns (or s to read them as seconds)");
  EXPECT_EQ(error_of(csv_with_times({"1403715524907143", "1403715524912143", "1403715524917143"}),
                     "log.csv"),
            "log.csv:2:1: times look like microseconds (1.4e15, median step 5e3); say "
            "--time-scale us (or s to read them as seconds)");
  EXPECT_EQ(
      error_of(csv_with_times({"1403715524907", "1403715524912", "1403715524917"}), "log.csv"),
      "log.csv:2:1: times look like milliseconds (1.4e12, median step 5); say "
      "--time-scale ms (or s to read them as seconds)");
  // One row: its magnitude alone.
  EXPECT_EQ(error_of(csv_with_times({"1403715524907143168"}), "log.csv"),
            "log.csv:2:1: times look like nanoseconds (1.4e18); say --time-scale ns (or s to "
            "read them as seconds)");
}

TEST(TimeScale, AutoReadsTheUnitFromTheStepsWhenTheMagnitudeMisleads) {
  // Nanoseconds since boot, 300 s in: a millisecond epoch by magnitude,
  // but 5e6 ms between rows is 83 minutes; as ns, 5 ms.
  EXPECT_EQ(error_of(csv_with_times({"300000000000", "300005000000", "300010000000"}), "b.csv"),
            "b.csv:2:1: times look like nanoseconds (3e11, median step 5e6); say --time-scale ns "
            "(or s to read them as seconds)");
  // Microseconds since boot, 20 s in, at 200 Hz: steps of 5000 "s".
  EXPECT_EQ(error_of(csv_with_times({"20000000", "20005000", "20010000"}), "b.csv"),
            "b.csv:2:1: times look like microseconds (2e7, median step 5e3); say --time-scale us "
            "(or s to read them as seconds)");
}

TEST(TimeScale, AutoRefusesNanosecondSteps) {
  std::vector<std::string> times;
  for (int i = 0; i < 200; ++i)
    times.push_back(std::to_string(i) + "e-9");
  EXPECT_EQ(error_of(csv_with_times(times), "fast.csv"),
            "fast.csv:2:1: times step by 1e-9 (median), too fine for seconds (over a megahertz); "
            "say --time-scale s to read them as seconds");
  EXPECT_EQ(parse_log(csv_with_times(times), "fast.csv", with_scale("s")).rows.size(), 200u);
}

TEST(TimeScale, AutoKeepsEpochSecondsAndPlainSeconds) {
  const PositionLog epoch =
      parse_log(csv_with_times({"1403715524.907", "1403715524.912"}), "e.csv");
  EXPECT_EQ(epoch.rows[1].t, 1403715524.912);
  const PositionLog plain = parse_log(csv_with_times({"0", "0.1", "0.2"}), "p.csv");
  EXPECT_EQ(plain.rows[2].t, 0.2);
  // Slow but not doubtful: a row a minute.
  EXPECT_EQ(parse_log(csv_with_times({"0", "60", "120"}), "m.csv").rows.size(), 3u);
}

TEST(TimeScale, AnUnknownScaleIsRefused) {
  EXPECT_EQ(error_of<ConfigError>(csv_with_times({"0", "1"}), "l.csv", with_scale("min")),
            "time-scale: expected one of auto, s, ms, us, ns, got 'min'");
}

TEST(TimeScale, WrittenTimesSplitAtThePoint) {
  const WrittenTime a = written_time("1403715524907143168", 1403715524907143168.0);
  EXPECT_EQ(a.whole, 1403715524907143168);
  EXPECT_EQ(a.fraction, 0.0);
  const WrittenTime b = written_time("-12.25", -12.25);
  EXPECT_EQ(b.whole, -12);
  EXPECT_EQ(b.fraction, -0.25);
  const WrittenTime c = written_time("1.5e3", 1500.0);  // an exponent: the double
  EXPECT_EQ(c.whole, 0);
  EXPECT_EQ(c.fraction, 1500.0);
  EXPECT_EQ(to_seconds(b, 1000), -0.01225);
  EXPECT_DOUBLE_EQ(to_seconds({1500, 0.5}, 1000), 1.5005);
}

// ------------------------------------------------------------- time window

LogReadOptions window(double start, double end) {
  LogReadOptions o;
  o.time.start = start;
  o.time.end = end;
  return o;
}

TEST(TimeWindow, KeepsTheRowsWithinItWithTheirLinesAndColumns) {
  std::string text = "t,pe,pn,pu,truth_pe,truth_pn\n";
  for (int i = 0; i < 10; ++i)
    text += std::to_string(i) + "," + std::to_string(10 * i) + ",0," + std::to_string(i + 100) +
            "," + std::to_string(i) + ",1\n";
  const PositionLog log = parse_log(text, "w.csv", window(2.5, 5));
  ASSERT_EQ(log.rows.size(), 3u);
  EXPECT_EQ(log.rows[0].t, 3.0);
  EXPECT_EQ(log.rows[2].t, 5.0);  // the end is kept
  EXPECT_EQ(log.rows[1].z, Vec2(40, 0));
  EXPECT_EQ(log.line, (std::vector<std::size_t>{5, 6, 7}));
  EXPECT_EQ(log.up, (std::vector<double>{103, 104, 105}));
  ASSERT_EQ(log.truth.size(), 3u);
  EXPECT_EQ(log.truth[2], Vec2(5, 1));
  // One side only.
  EXPECT_EQ(parse_log(text, "w.csv", window(-INFINITY, 0)).rows.size(), 1u);
  EXPECT_EQ(parse_log(text, "w.csv", window(8, INFINITY)).rows.size(), 2u);
}

TEST(TimeWindow, IsInSecondsAfterTheScale) {
  LogReadOptions o = window(1403715524.91, 1403715524.92);
  o.format = "euroc";
  // Rows at .907, .912, .917, .922: two inside.
  EXPECT_EQ(parse_log(euroc_text(4), "gt.csv", o).rows.size(), 2u);
}

TEST(TimeWindow, AnEmptyWindowNamesTheLogsSpan) {
  EXPECT_EQ(error_of(csv_with_times({"0", "0.5", "9"}), "w.csv", window(20, 30)),
            "w.csv: no rows in the time window [20, 30] s (--t-start, --t-end); the log spans [0, "
            "9] s");
  EXPECT_EQ(error_of(csv_with_times({"0", "0.5", "9"}), "w.csv", window(0.6, 0.7)),
            "w.csv: no rows in the time window [0.6, 0.7] s (--t-start, --t-end); the log spans "
            "[0, 9] s");
  EXPECT_EQ(error_of<ConfigError>(csv_with_times({"0", "1"}), "w.csv", window(5, 1)),
            "t-start: 5 is after t-end 1; the window keeps t-start <= t <= t-end");
}

}  // namespace
}  // namespace tsp
