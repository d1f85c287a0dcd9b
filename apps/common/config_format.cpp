#include "config_format.hpp"

#include <iterator>
#include <memory>
#include <string>

#include "core/error.hpp"
#include "core/printable.hpp"
#include "io/atomic_output.hpp"
#include "io/config_reader.hpp"
#include "io/csv_reader.hpp"
#include "io/read_file.hpp"
#include "run/config_toml.hpp"

namespace tsp::cli {

namespace {

// Reads with parse_config; writes (config_to_str) as CLI11's TOML does.
class TspConfig : public CLI::ConfigTOML {
 public:
  TspConfig(const CLI::App& app, bool filter_settings)
      : app_(app), filter_settings_(filter_settings) {}

  std::vector<CLI::ConfigItem> from_config(std::istream& in) const override {
    const std::string streamed{std::istreambuf_iterator<char>(in),
                               std::istreambuf_iterator<char>()};
    // CLI11 hands over a stream only; the file's name is the --config value.
    const CLI::Option* opt = app_.get_config_ptr();
    const std::string name = opt && opt->count() > 0 ? opt->results().back() : "config";
    // The stream was opened before a commit a killed tsp-tune left half
    // done could be completed; once it is, the file is read again.
    std::string text = streamed;
    if (opt && opt->count() > 0 && complete_interrupted_commits(name)) text = read_file(name);
    std::vector<CLI::ConfigItem> out;
    try {
      for (const ConfigEntry& e : parse_config(text, name)) {
        // CLI11 would say "INI was not able to parse KEY": say where it is.
        if (app_.get_allow_config_extras() == CLI::config_extras_mode::error &&
            !app_.get_option_no_throw("--" + e.key))
          throw InputError(name, e.line, 0,
                           "unknown setting '" + e.key + "'; the keys are the long options");
        // A filter setting's value is read here, where its line is known:
        // "FILE:LINE: max-gap: expected a number, got 'abc'". Its range is
        // checked with the command line's, later.
        if (filter_settings_) check_value(name, e);
        CLI::ConfigItem item;
        item.name = e.key;
        item.inputs = e.values;
        out.push_back(std::move(item));
      }
    } catch (const InputError& e) {
      throw CLI::ConfigError(printable(e.what()));
    }
    return out;
  }

 private:
  static void check_value(const std::string& name, const ConfigEntry& e) {
    for (const SettingKey& k : setting_keys()) {
      if (e.key != k.key) continue;
      FilterConfig scratch;
      std::vector<std::string> values = e.values;
      if (k.kind == SettingKey::Kind::List && !e.array) values = split_items(values);
      try {
        apply_setting(k, scratch, values);
      } catch (const ConfigError& error) {
        throw InputError(name, e.line, 0, error.what());
      }
      return;
    }
  }
  const CLI::App& app_;
  bool filter_settings_;
};

}  // namespace

void use_tsp_config_format(CLI::App& app, bool filter_settings) {
  app.config_formatter(std::make_shared<TspConfig>(app, filter_settings));
}

std::vector<std::string> split_items(const std::vector<std::string>& values) {
  std::vector<std::string> items;
  for (const std::string& v : values) {
    std::size_t pos = 0;
    while (true) {
      const std::size_t end = v.find(',', pos);
      const std::string_view item =
          std::string_view(v).substr(pos, end == v.npos ? v.npos : end - pos);
      items.emplace_back(tsp::detail::trim(item));
      if (end == std::string::npos) break;
      pos = end + 1;
    }
  }
  return items;
}

CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& value) {
        double x = 0;
        if (parse_number(value, x) != NumberParse::Ok || !(x > 0))
          return "expected a number > 0, got " + quoted_excerpt(value);
        return std::string();
      },
      "POSITIVE");
}

}  // namespace tsp::cli
