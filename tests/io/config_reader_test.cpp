// The config grammar every tool's --config and config.toml share.
#include "io/config_reader.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace tsp {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_config(text, "c.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigReader, ReadsScalarsQuotedTextArraysAndComments) {
  const auto e = parse_config(
      "# header\n\nq-ee=0.5\n fit-window = \"2s\"  # seconds\nhorizons=[0.5, 1,2 ]\n"
      "col-t=\"a \\\"b\\\" \\\\c\"\nname=bare word # note\nempty=[]\nlit='x#y'\n"
      "list=[\"a,b\", c d]\n",
      "c.toml");
  ASSERT_EQ(e.size(), 8u);
  EXPECT_EQ(e[0].key, "q-ee");
  EXPECT_EQ(e[0].values, std::vector<std::string>{"0.5"});
  EXPECT_EQ(e[0].line, 3u);
  EXPECT_FALSE(e[0].array);
  EXPECT_EQ(e[1].values, std::vector<std::string>{"2s"});
  EXPECT_EQ(e[2].values, (std::vector<std::string>{"0.5", "1", "2"}));
  EXPECT_TRUE(e[2].array);
  EXPECT_EQ(e[3].values, std::vector<std::string>{"a \"b\" \\c"});
  EXPECT_EQ(e[4].values, std::vector<std::string>{"bare word"});
  EXPECT_TRUE(e[5].values.empty());
  EXPECT_TRUE(e[5].array);
  EXPECT_EQ(e[6].values, std::vector<std::string>{"x#y"});
  EXPECT_EQ(e[7].values, (std::vector<std::string>{"a,b", "c d"}));
}

TEST(ConfigReader, WhatItWritesReadsBack) {
  const std::vector<std::string> names{"plain", "b ar", "with,comma", " lead", "q\"uote", "1.5"};
  const std::string text = "k=" + config_array(names) + "\n" + "s=" + config_scalar("x \"y\"") +
                           "\nn=" + config_scalar("1e-3") + "\nb=" + config_scalar("true") + "\n";
  const auto e = parse_config(text, "c.toml");
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e[0].values, names);
  EXPECT_EQ(e[1].values, std::vector<std::string>{"x \"y\""});
  EXPECT_EQ(text.substr(text.find("n=")), "n=1e-3\nb=true\n");  // numbers and booleans bare
  EXPECT_EQ(config_array({"foo", "b ar"}), "[foo,b ar]");
}

TEST(ConfigReader, RefusesWhatItCannotRead) {
  EXPECT_EQ(error_of("[filter]\n"),
            "c.toml:1:1: sections ([name]) are not read; give each setting as key = value");
  EXPECT_EQ(error_of("\n  just words\n"),
            "c.toml:2:3: expected key = value (a key of letters, digits, '-', '_' or '.')");
  EXPECT_EQ(error_of("a=\"open\n"), "c.toml:1:3: unclosed quote \"; a value ends on its line");
  EXPECT_EQ(error_of("a=[1,2\n"), "c.toml:1:7: unclosed array; expected ']' on the same line");
  EXPECT_EQ(error_of("a=\n"),
            "c.toml:1:3: no value after '='; expected a number, a word, \"text\" or [a, b]");
  EXPECT_EQ(error_of("a=\"x\" y\n"),
            "c.toml:1:7: unexpected text after the value; one key = value per line");
  EXPECT_EQ(error_of("a=1\nb=2\na=3\n"), "c.toml:3:1: 'a' is given twice (also on line 1)");
}

}  // namespace
}  // namespace tsp
