// Logs in every format behind the one interface: the CSV contract and TUM
// (ULog has its own tests, ulog_test.cpp).
#include "io/log_formats.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace tsp {
namespace {

const char* kTum =
    "# timestamp tx ty tz qx qy qz qw\n"
    "1403638158.195 -1.25 2.5  0.75 0 0 0 1\n"
    "1403638158.245\t-1.20 2.55 0.80 0 0 0.1 0.995\n";

TEST(LogFormats, TumIsRecognisedAndReadAsPositions) {
  const PositionLog log = parse_log(kTum, "v.txt");
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_EQ(log.rows[0].t, 1403638158.195);
  EXPECT_EQ(log.rows[1].z, Vec2(-1.20, 2.55));
  EXPECT_TRUE(log.rows[1].has_position);
  EXPECT_FALSE(log.rows[1].has_noise);
  ASSERT_EQ(log.up.size(), 2u);
  EXPECT_EQ(log.up[0], 0.75);
  EXPECT_EQ(log.line, (std::vector<std::size_t>{2, 3}));
  EXPECT_FALSE(log.has_truth());
}

TEST(LogFormats, TheContractsCsvIsTheFallbackAndFormatsCanBeNamed) {
  const PositionLog csv = parse_log("t,pe,pn\n0,1,2\n1,2,3\n", "l.csv");
  EXPECT_EQ(csv.rows.size(), 2u);
  // Named: a TUM file read as CSV is refused by the CSV reader's own rules.
  EXPECT_THROW(parse_log(kTum, "v.txt", {{}, "csv"}), InputError);
  EXPECT_EQ(parse_log(kTum, "v.txt", {{}, "tum"}).rows.size(), 2u);
  try {
    parse_log(kTum, "v.txt", {{}, "kml"});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "format: expected auto, ulog, ros1, ros2, euroc, tum, csv, got 'kml'");
  }
}

TEST(LogFormats, TumErrorsNameTheLine) {
  const auto error = [](const std::string& text) {
    try {
      parse_log(text, "v.txt", {{}, "tum"});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("1 2 3 4 5 6 7 8\n2 1 1 1 0 0 0\n"),
            "v.txt:2: expected 8 numbers (TUM: t x y z qx qy qz qw)");
  EXPECT_EQ(error("1 2 3 4 5 6 7 8\n1 2 3 4 5 6 7 8\n"), "v.txt:2:1: time does not increase");
  EXPECT_EQ(error("1 2 y 4 5 6 7 8\n"), "v.txt:1:3: expected a number for y, got 'y'");
  EXPECT_EQ(error("# nothing\n"), "v.txt: no poses (TUM: t x y z qx qy qz qw)");
}

}  // namespace
}  // namespace tsp
