#include "io/config_reader.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "io/csv_reader.hpp"

namespace tsp {

namespace {

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

bool is_key_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
         c == '_' || c == '.';
}

// One line's value, read left to right; `pos` is 0-based in the line.
class ValueParser {
 public:
  ValueParser(std::string_view line, std::size_t pos, const std::string& name, std::size_t line_no)
      : line_(line), pos_(pos), name_(name), line_no_(line_no) {}

  /// The value after "key =": its elements, and whether it was an array.
  void parse(ConfigEntry& entry);

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(name_, line_no_, pos_ + 1, message);
  }
  void skip_blanks() {
    while (pos_ < line_.size() && is_blank(line_[pos_]))
      ++pos_;
  }
  bool at_end_or_comment() const { return pos_ >= line_.size() || line_[pos_] == '#'; }
  std::string quoted();
  std::string bare(bool in_array);

  std::string_view line_;
  std::size_t pos_;
  const std::string& name_;
  std::size_t line_no_;
};

std::string ValueParser::quoted() {
  const char quote = line_[pos_];
  const std::size_t start = pos_++;
  std::string s;
  while (pos_ < line_.size() && line_[pos_] != quote) {
    // Basic strings ("...") escape '"' and '\'; literal ones ('...') do not.
    if (quote == '"' && line_[pos_] == '\\' && pos_ + 1 < line_.size()) ++pos_;
    s.push_back(line_[pos_++]);
  }
  if (pos_ >= line_.size()) {
    pos_ = start;
    fail(std::string("unclosed quote ").append(1, quote).append("; a value ends on its line"));
  }
  ++pos_;  // the closing quote
  return s;
}

std::string ValueParser::bare(bool in_array) {
  const std::size_t start = pos_;
  while (pos_ < line_.size() && !(in_array && (line_[pos_] == ',' || line_[pos_] == ']'))) {
    // A comment starts at a '#' with a blank before it.
    if (line_[pos_] == '#' && pos_ > start && is_blank(line_[pos_ - 1])) break;
    ++pos_;
  }
  std::string_view v = line_.substr(start, pos_ - start);
  while (!v.empty() && is_blank(v.back()))
    v.remove_suffix(1);
  return std::string(v);
}

void ValueParser::parse(ConfigEntry& entry) {
  skip_blanks();
  if (at_end_or_comment())
    fail("no value after '='; expected a number, a word, \"text\" or [a, b]");
  if (line_[pos_] == '[') {
    entry.array = true;
    ++pos_;
    skip_blanks();
    if (pos_ < line_.size() && line_[pos_] == ']') {
      ++pos_;
    } else {
      while (true) {
        skip_blanks();
        if (pos_ >= line_.size()) fail("unclosed array; expected ']' on the same line");
        entry.values.push_back(line_[pos_] == '"' || line_[pos_] == '\'' ? quoted() : bare(true));
        skip_blanks();
        if (pos_ < line_.size() && line_[pos_] == ',') {
          ++pos_;
          continue;
        }
        if (pos_ < line_.size() && line_[pos_] == ']') {
          ++pos_;
          break;
        }
        if (at_end_or_comment()) fail("unclosed array; expected ']' on the same line");
        fail("expected ',' or ']' in the array");
      }
    }
  } else {
    entry.values.push_back(line_[pos_] == '"' || line_[pos_] == '\'' ? quoted() : bare(false));
  }
  skip_blanks();
  if (!at_end_or_comment()) fail("unexpected text after the value; one key = value per line");
}

}  // namespace

std::vector<ConfigEntry> parse_config(std::string_view text, const std::string& name) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  std::vector<ConfigEntry> entries;
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::size_t i = 0;
    while (i < line.size() && is_blank(line[i]))
      ++i;
    if (i == line.size() || line[i] == '#') continue;
    if (line[i] == '[')
      throw InputError(name, line_no, i + 1,
                       "sections ([name]) are not read; give each setting as key = value");
    std::size_t k = i;
    while (k < line.size() && is_key_char(line[k]))
      ++k;
    std::size_t eq = k;
    while (eq < line.size() && is_blank(line[eq]))
      ++eq;
    if (k == i || eq >= line.size() || line[eq] != '=')
      throw InputError(name, line_no, i + 1,
                       "expected key = value (a key of letters, digits, '-', '_' or '.')");
    ConfigEntry entry;
    entry.key = std::string(line.substr(i, k - i));
    entry.line = line_no;
    for (const ConfigEntry& e : entries)
      if (e.key == entry.key)
        throw InputError(
            name, line_no, i + 1,
            "'" + entry.key + "' is given twice (also on line " + std::to_string(e.line) + ")");
    ValueParser(line, eq + 1, name, line_no).parse(entry);
    entries.push_back(std::move(entry));
  }
  return entries;
}

namespace {
// "value" with '"' and '\' escaped: what ValueParser::quoted reads back.
std::string quote(const std::string& value) {
  std::string q = "\"";
  for (char c : value) {
    if (c == '"' || c == '\\') q.push_back('\\');
    q.push_back(c);
  }
  return q + "\"";
}
}  // namespace

std::string config_scalar(const std::string& value) {
  double x = 0;
  if (value == "true" || value == "false" || parse_number(value, x) == NumberParse::Ok)
    return value;
  return quote(value);
}

std::string config_array(const std::vector<std::string>& values) {
  std::string a = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string& v = values[i];
    const bool bare = !v.empty() && !is_blank(v.front()) && !is_blank(v.back()) &&
                      v.find_first_of(",\"'[]#\\") == std::string::npos;
    if (i) a += ',';
    a += bare ? v : quote(v);
  }
  return a + "]";
}

}  // namespace tsp
