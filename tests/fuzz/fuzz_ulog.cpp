// The PX4 ULog reader (lib/io/ulog.hpp), a binary format whose every length
// comes from the file: the parse, then everything a tool asks of the log
// (each series' times, every number of every row, the topic table), then
// the log as tsp-filter reads it.

#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "io/log_formats.hpp"
#include "io/ulog.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = tsp::fuzz::text_of(data, size);
  tsp::fuzz::allow_input_errors([&] {
    const tsp::ulog::Log log = tsp::ulog::parse(bytes, "flight.ulg");
    (void)tsp::ulog::topic_table(log);
    for (const tsp::ulog::Series& s : log.series) {
      (void)log.timestamps_us(s);
      (void)log.field_list(s);
      for (const auto& field : s.format->fields) {
        // A field by its name; an array by its first and last element.
        std::vector<std::string> paths = {field.name};
        if (field.is_array)
          paths = {field.name + "[0]", field.name + "[" + std::to_string(field.count - 1) + "]"};
        for (const std::string& path : paths) {
          if (!log.has_scalar(s, path)) continue;
          const tsp::ulog::Scalar x = log.scalar(s, path);
          for (std::size_t row : s.rows)
            (void)log.value(row, x);
        }
      }
    }
  });
  tsp::fuzz::allow_input_errors(
      [&] { (void)tsp::parse_log(bytes, "flight.ulg", {.format = "ulog"}); });
  return 0;
}
