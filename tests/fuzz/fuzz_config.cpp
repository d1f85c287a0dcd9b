// The config reader (lib/io/config_reader.hpp) and what turns its entries
// into a filter run's settings (parse_config_toml). Past the reader, two
// promises: settings read from a file are written back (config.toml) as a
// file that reads to the same settings, and a value written by
// config_scalar or config_array reads back as itself.

#include <set>
#include <string>

#include "fuzz_support.hpp"
#include "io/config_reader.hpp"
#include "run/config_toml.hpp"

namespace {

using tsp::fuzz::expect;

void check_values_read_back(const tsp::ConfigEntry& e) {
  const std::string line =
      "k=" + (e.array ? tsp::config_array(e.values) : tsp::config_scalar(e.values.front()));
  const std::vector<tsp::ConfigEntry> back = tsp::parse_config(line, "written");
  expect(back.size() == 1 && back[0].values == e.values && back[0].array == e.array,
         "a value written by config_scalar/config_array reads back as itself");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = tsp::fuzz::text_of(data, size);
  tsp::fuzz::allow_input_errors([&] {
    const std::vector<tsp::ConfigEntry> entries = tsp::parse_config(text, "config.toml");
    std::set<std::string> keys;
    for (const tsp::ConfigEntry& e : entries) {
      expect(keys.insert(e.key).second, "no key twice");
      expect(e.line >= 1, "a 1-based line");
      expect(e.array || e.values.size() == 1, "one value for a scalar");
      check_values_read_back(e);
    }
  });
  tsp::fuzz::allow_input_errors([&] {
    const tsp::FilterConfig c = tsp::parse_config_toml(text, "config.toml");
    try {
      c.settings.validate();
    } catch (const tsp::ConfigError&) {
      return;  // out of range: tsp-filter says so and stops (exit 2)
    }
    // Not in allow_input_errors: the writer's own file must read back.
    const std::string written = tsp::config_toml(c, "fuzz");
    std::string again;
    try {
      again = tsp::config_toml(tsp::parse_config_toml(written, "written"), "fuzz");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "fuzz: config.toml written for these settings:\n%s\nis refused: %s\n",
                   written.c_str(), e.what());
      std::abort();
    }
    expect(again == written, "config.toml reads back to the same settings");
  });
  return 0;
}
