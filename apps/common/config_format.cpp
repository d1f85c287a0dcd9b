#include "config_format.hpp"

#include <iterator>
#include <memory>
#include <string>

#include "core/error.hpp"
#include "io/config_reader.hpp"

namespace tsp::cli {

namespace {

// Reads with parse_config; writes (config_to_str) as CLI11's TOML does.
class TspConfig : public CLI::ConfigTOML {
 public:
  explicit TspConfig(const CLI::App& app) : app_(app) {}

  std::vector<CLI::ConfigItem> from_config(std::istream& in) const override {
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    // CLI11 hands over a stream only; the file's name is the --config value.
    const CLI::Option* opt = app_.get_config_ptr();
    const std::string name = opt && opt->count() > 0 ? opt->results().back() : "config";
    std::vector<CLI::ConfigItem> out;
    try {
      for (const ConfigEntry& e : parse_config(text, name)) {
        // CLI11 would say "INI was not able to parse KEY": say where it is.
        if (app_.get_allow_config_extras() == CLI::config_extras_mode::error &&
            !app_.get_option_no_throw("--" + e.key))
          throw InputError(name, e.line, 0,
                           "unknown setting '" + e.key + "'; the keys are the long options");
        CLI::ConfigItem item;
        item.name = e.key;
        item.inputs = e.values;
        out.push_back(std::move(item));
      }
    } catch (const InputError& e) {
      throw CLI::ConfigError(e.what());
    }
    return out;
  }

 private:
  const CLI::App& app_;
};

}  // namespace

void use_tsp_config_format(CLI::App& app) {
  app.config_formatter(std::make_shared<TspConfig>(app));
}

}  // namespace tsp::cli
