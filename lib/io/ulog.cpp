#include "io/ulog.hpp"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>
#include <limits>

#include "core/error.hpp"

namespace tsp::ulog {

namespace {

constexpr unsigned char kMagic[7] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
constexpr std::size_t kHeaderSize = 16;
constexpr std::size_t kMessageHeader = 3;          // uint16 msg_size, uint8 msg_type
constexpr std::size_t kFlagBitsSize = 40;          // compat[8], incompat[8], appended_offsets[3]
constexpr std::size_t kMaxFormatSize = 65535 - 2;  // a data message's size field is 16 bits
constexpr std::size_t kMaxNesting = 32;            // PX4 nests two deep; deeper is a corrupt file

[[noreturn]] void fail(const std::string& file, std::size_t at, const std::string& message) {
  throw InputError(file, 0, 0, "at byte " + std::to_string(at) + ": " + message);
}

// A name from the file as it may appear in a one-line message: cut, and
// with anything unprintable replaced.
std::string shown(std::string_view s) {
  constexpr std::size_t kMax = 60;
  std::string out = "'";
  for (std::size_t i = 0; i < s.size() && i < kMax; ++i)
    out += (s[i] >= 0x20 && s[i] < 0x7f) ? s[i] : '?';
  return out + (s.size() > kMax ? "...'" : "'");
}

std::uint64_t load_unsigned(const char* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = n; i-- > 0;)
    v = (v << 8) | static_cast<unsigned char>(p[i]);  // little-endian, whatever the host
  return v;
}
std::uint16_t u16(std::string_view b, std::size_t at) {
  return static_cast<std::uint16_t>(load_unsigned(b.data() + at, 2));
}
std::uint64_t u64(std::string_view b, std::size_t at) {
  return load_unsigned(b.data() + at, 8);
}

struct BasicType {
  std::string_view name;
  Type type;
  std::size_t size;
};
constexpr BasicType kBasic[] = {
    {"int8_t", Type::Int8, 1},     {"uint8_t", Type::UInt8, 1},   {"int16_t", Type::Int16, 2},
    {"uint16_t", Type::UInt16, 2}, {"int32_t", Type::Int32, 4},   {"uint32_t", Type::UInt32, 4},
    {"int64_t", Type::Int64, 8},   {"uint64_t", Type::UInt64, 8}, {"float", Type::Float, 4},
    {"double", Type::Double, 8},   {"bool", Type::Bool, 1},       {"char", Type::Char, 1},
};

std::size_t size_of(Type t) {
  for (const BasicType& b : kBasic)
    if (b.type == t) return b.size;
  return 0;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\0'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0'))
    s.remove_suffix(1);
  return s;
}

// "3" of "float[3]", within what a message can hold.
bool parse_count(std::string_view digits, std::size_t& n) {
  if (digits.empty() || digits.size() > 5) return false;
  n = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return false;
    n = n * 10 + static_cast<std::size_t>(c - '0');
  }
  return n >= 1 && n <= kMaxFormatSize;
}

// "name:type field;type[n] field;..." (the spec's message_format_s).
MessageFormat parse_format(std::string_view text, const std::string& file, std::size_t at) {
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0)
    fail(file, at, "format message " + shown(text) + " is not 'name:type field;...'");
  MessageFormat f;
  f.name = std::string(text.substr(0, colon));
  f.at = at;
  std::string_view rest = text.substr(colon + 1);
  while (!rest.empty()) {
    const std::size_t semi = rest.find(';');
    const std::string_view piece = trim(rest.substr(0, semi));
    rest = semi == std::string_view::npos ? std::string_view{} : rest.substr(semi + 1);
    if (piece.empty()) continue;  // the ';' that ends the list
    const std::size_t space = piece.find(' ');
    if (space == std::string_view::npos)
      fail(file, at, "format " + shown(f.name) + ": field " + shown(piece) + " is not 'type name'");
    Field field;
    std::string_view type = piece.substr(0, space);
    field.name = std::string(trim(piece.substr(space + 1)));
    if (field.name.empty()) fail(file, at, "format " + shown(f.name) + ": a field without a name");
    if (const std::size_t bracket = type.find('['); bracket != std::string_view::npos) {
      if (type.back() != ']' ||
          !parse_count(type.substr(bracket + 1, type.size() - bracket - 2), field.count))
        fail(file, at,
             "format " + shown(f.name) + ": field " + shown(piece) +
                 ": expected an array length 1..65533 in type[n]");
      field.is_array = true;
      type = type.substr(0, bracket);
    }
    field.type_name = std::string(type);
    field.type = Type::Nested;
    for (const BasicType& b : kBasic)
      if (b.name == type) field.type = b.type;
    f.fields.push_back(std::move(field));
  }
  if (f.fields.empty()) fail(file, at, "format " + shown(f.name) + " has no fields");
  return f;
}

// Offsets and sizes of `f` and of the formats it nests; `path` holds the
// formats being resolved, so a format that contains itself is named.
void resolve(std::map<std::string, MessageFormat>& formats, MessageFormat& f,
             const std::string& file, std::vector<const MessageFormat*>& path) {
  if (f.resolved) return;
  for (const MessageFormat* p : path)
    if (p == &f) fail(file, f.at, "format " + shown(f.name) + " contains itself");
  if (path.size() >= kMaxNesting)
    fail(file, f.at, "formats nested more than 32 deep at " + shown(f.name));
  path.push_back(&f);
  std::size_t size = 0;
  for (Field& field : f.fields) {
    std::size_t element = size_of(field.type);
    if (field.type == Type::Nested) {
      const auto it = formats.find(field.type_name);
      if (it == formats.end())
        fail(file, f.at,
             "format " + shown(f.name) + ": field " + shown(field.name) + " has type " +
                 shown(field.type_name) + ", neither a basic type nor a format of the log");
      resolve(formats, it->second, file, path);
      element = it->second.size;
    }
    field.offset = size;
    size += element * field.count;  // both at most kMaxFormatSize: no overflow
    if (size > kMaxFormatSize)
      fail(file, f.at, "format " + shown(f.name) + " is larger than a data message can be");
  }
  path.pop_back();
  f.size = size;
  const Field& last = f.fields.back();
  f.trailing_padding = last.is_padding() ? size - last.offset : 0;
  f.resolved = true;
}

// The appended-data offsets of a 'B' message: where the data section goes on.
std::vector<std::size_t> appended_offsets(std::string_view bytes, std::size_t body,
                                          std::size_t size, const std::string& file) {
  if (size < kFlagBitsSize)
    fail(file, body - kMessageHeader,
         "flag bits message ('B') of " + std::to_string(size) + " bytes; expected 40 or more");
  const unsigned char incompat0 = static_cast<unsigned char>(bytes[body + 8]);
  bool unknown = (incompat0 & ~1u) != 0;
  for (std::size_t i = 1; i < 8; ++i)
    unknown = unknown || bytes[body + 8 + i] != 0;
  if (unknown)
    fail(file, body + 8,
         "incompatible flag bits this reader does not know are set; the ULog spec says to refuse "
         "such a log");
  std::vector<std::size_t> offsets;
  if ((incompat0 & 1u) == 0) return offsets;  // no appended data
  for (std::size_t i = 0; i < 3; ++i) {
    const std::uint64_t off = u64(bytes, body + 16 + 8 * i);
    if (off == 0) continue;
    if (off > bytes.size())
      fail(file, body + 16 + 8 * i,
           "appended data at byte " + std::to_string(off) + ", past the end of the file (" +
               std::to_string(bytes.size()) + " bytes): the file is cut short");
    if (off <= body + size || (!offsets.empty() && off <= offsets.back()))
      fail(file, body + 16 + 8 * i,
           "appended data offset " + std::to_string(off) + " is not after the flag bits and " +
               "the offsets before it");
    offsets.push_back(static_cast<std::size_t>(off));
  }
  return offsets;
}

// One segment of a path: "q[2]" -> name "q", index 2.
bool split_segment(std::string_view seg, std::string_view& name, std::size_t& index,
                   bool& indexed) {
  indexed = false;
  const std::size_t bracket = seg.find('[');
  name = seg.substr(0, bracket);
  if (bracket == std::string_view::npos) return !name.empty();
  if (seg.back() != ']') return false;
  const std::string_view digits = seg.substr(bracket + 1, seg.size() - bracket - 2);
  if (digits.empty() || digits.size() > 5) return false;
  index = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return false;
    index = index * 10 + static_cast<std::size_t>(c - '0');
  }
  indexed = true;
  return !name.empty();
}

bool locate(const std::map<std::string, MessageFormat>& formats, const MessageFormat& f,
            std::string_view path, std::size_t base, Scalar& out, std::size_t depth) {
  if (depth > kMaxNesting) return false;
  const std::size_t dot = path.find('.');
  const std::string_view seg = path.substr(0, dot);
  const std::string_view rest =
      dot == std::string_view::npos ? std::string_view{} : path.substr(dot + 1);
  std::string_view name;
  std::size_t index = 0;
  bool indexed = false;
  if (!split_segment(seg, name, index, indexed)) return false;
  for (const Field& field : f.fields) {
    if (field.name != name || field.is_padding()) continue;
    if (indexed != field.is_array || index >= field.count) return false;
    if (field.type == Type::Nested) {
      const auto it = formats.find(field.type_name);
      if (dot == std::string_view::npos || it == formats.end()) return false;
      return locate(formats, it->second, rest, base + field.offset + index * it->second.size, out,
                    depth + 1);
    }
    if (dot != std::string_view::npos || field.type == Type::Char) return false;
    out.type = field.type;
    out.offset = base + field.offset + index * size_of(field.type);
    return true;
  }
  return false;
}

void list_fields(const std::map<std::string, MessageFormat>& formats, const MessageFormat& f,
                 const std::string& prefix, std::size_t limit, std::size_t depth,
                 std::vector<std::string>& names, std::size_t& more) {
  for (const Field& field : f.fields) {
    if (field.is_padding() || field.type == Type::Char) continue;
    const std::string name =
        prefix + field.name + (field.is_array ? "[" + std::to_string(field.count) + "]" : "");
    const auto it = formats.find(field.type_name);
    if (field.type == Type::Nested && it != formats.end() && depth < kMaxNesting) {
      list_fields(formats, it->second, name + ".", limit, depth + 1, names, more);
    } else if (names.size() < limit) {
      names.push_back(name);
    } else {
      ++more;
    }
  }
}

}  // namespace

bool is_ulog(std::string_view bytes) {
  return bytes.size() >= sizeof kMagic && std::memcmp(bytes.data(), kMagic, sizeof kMagic) == 0;
}

Log parse(std::string_view bytes, const std::string& name) {
  const std::size_t magic_seen = std::min(bytes.size(), sizeof kMagic);
  if (bytes.empty() || std::memcmp(bytes.data(), kMagic, magic_seen) != 0)
    throw InputError(name, 0, 0, "not a ULog file (it does not begin with 'ULog' 01 12 35)");
  if (bytes.size() < kHeaderSize)
    fail(name, bytes.size(), "the file ends inside the 16-byte ULog header");
  Log log;
  log.name = name;
  log.bytes = bytes;
  log.version = static_cast<unsigned char>(bytes[7]);
  log.start_us = u64(bytes, 8);

  std::map<std::pair<std::string, unsigned>, std::size_t> series_of;
  std::vector<int> subscribed(65536, -1);  // msg_id -> series index
  std::vector<std::size_t> appended;       // where the data goes on after a cut
  std::size_t next_appended = 0;
  bool in_data = false;
  std::size_t pos = kHeaderSize;
  for (;;) {
    const std::size_t end =
        next_appended < appended.size() ? appended[next_appended] : bytes.size();
    if (pos >= end) {
      if (end == bytes.size()) break;
      pos = end;
      ++next_appended;
      continue;
    }
    const std::size_t left = end - pos;
    const std::size_t size = left >= kMessageHeader ? u16(bytes, pos) : 0;
    if (left < kMessageHeader || size > left - kMessageHeader) {
      // The spec: a log may end in the middle of a message, which is then
      // discarded; so may the part before appended data.
      if (!in_data)
        fail(name, pos,
             end == bytes.size()
                 ? "the file ends inside its definitions (a message cut short); no data follows"
                 : "appended data begins inside the definitions");
      log.cut_at.push_back(pos);
      pos = end;
      continue;
    }
    const std::size_t at = pos, body = pos + kMessageHeader;
    const char type = bytes[pos + 2];
    pos = body + size;
    const auto need = [&](std::size_t n, const char* what) {
      if (size < n)
        fail(name, at,
             std::string(what) + " of " + std::to_string(size) + " bytes; expected at least " +
                 std::to_string(n));
    };
    switch (type) {
      case 'B':
        if (at != kHeaderSize)
          fail(name, at, "flag bits message ('B') not right after the header, as the spec asks");
        appended = appended_offsets(bytes, body, size, name);
        log.appended_parts = appended.size();
        break;
      case 'F': {
        MessageFormat f = parse_format(bytes.substr(body, size), name, at);
        const auto [it, added] = log.formats.emplace(f.name, f);
        if (!added)
          fail(name, at,
               "format " + shown(f.name) + " is defined twice (also at byte " +
                   std::to_string(it->second.at) + ")");
        break;
      }
      case 'I':
      case 'P': {
        need(1, type == 'I' ? "info message ('I')" : "parameter message ('P')");
        const std::size_t key_len = static_cast<unsigned char>(bytes[body]);
        if (key_len > size - 1) fail(name, at, "info key longer than its message");
        const std::string_view key = bytes.substr(body + 1, key_len);
        if (type == 'I' && key.rfind("char[", 0) == 0 && key.find(' ') != std::string_view::npos)
          log.info.emplace_back(std::string(key.substr(key.find(' ') + 1)),
                                std::string(bytes.substr(body + 1 + key_len, size - 1 - key_len)));
        break;
      }
      case 'M':
      case 'Q': {
        need(2, type == 'M' ? "info multi message ('M')" : "default parameter message ('Q')");
        if (static_cast<unsigned char>(bytes[body + 1]) > size - 2)
          fail(name, at, "key longer than its message");
        break;
      }
      case 'A': {
        need(4, "subscription message ('A')");
        in_data = true;
        const unsigned instance = static_cast<unsigned char>(bytes[body]);
        const std::uint16_t msg_id = u16(bytes, body + 1);
        const std::string topic(bytes.substr(body + 3, size - 3));
        const auto f = log.formats.find(topic);
        if (f == log.formats.end())
          fail(name, at, "subscription of " + shown(topic) + ", which no format message defines");
        std::vector<const MessageFormat*> path;
        resolve(log.formats, f->second, name, path);
        const auto [it, added] = series_of.emplace(std::pair{topic, instance}, log.series.size());
        if (added) log.series.push_back({topic, instance, &f->second, {}, at});
        subscribed[msg_id] = static_cast<int>(it->second);
        break;
      }
      case 'R':
        need(2, "unsubscription message ('R')");
        subscribed[u16(bytes, body)] = -1;
        break;
      case 'D': {
        need(2, "data message ('D')");
        const std::uint16_t msg_id = u16(bytes, body);
        if (subscribed[msg_id] < 0)
          fail(name, at,
               "data of msg_id " + std::to_string(msg_id) + ", which no subscription ('A') names");
        Series& s = log.series[static_cast<std::size_t>(subscribed[msg_id])];
        const std::size_t data = size - 2, full = s.format->size;
        if (data > full || data < full - s.format->trailing_padding)
          fail(name, at,
               "a row of " + shown(s.topic) + " of " + std::to_string(data) +
                   " bytes; its format has " + std::to_string(full) +
                   (s.format->trailing_padding
                        ? " (" + std::to_string(full - s.format->trailing_padding) +
                              " without its trailing padding)"
                        : std::string()));
        s.rows.push_back(body + 2);
        break;
      }
      case 'L':
        need(9, "logged string ('L')");
        in_data = true;
        ++log.logged_strings;
        break;
      case 'C':
        need(11, "tagged logged string ('C')");
        in_data = true;
        ++log.logged_strings;
        break;
      case 'S':
        need(8, "sync message ('S')");
        break;
      case 'O':
        need(2, "dropout message ('O')");
        ++log.dropouts;
        log.dropout_ms += u16(bytes, body);
        break;
      default:
        ++log.unknown_messages;  // the spec: ignore unknown messages
        break;
    }
  }
  if (!in_data) fail(name, bytes.size(), "the file ends after its definitions; no data follows");
  return log;
}

const Series* Log::find(std::string_view topic, unsigned instance) const {
  for (const Series& s : series)
    if (s.topic == topic && s.instance == instance) return &s;
  return nullptr;
}

std::string Log::series_list() const {
  std::string out;
  for (const Series& s : series)
    out += (out.empty() ? "" : ", ") + s.topic + "[" + std::to_string(s.instance) + "]";
  return out.empty() ? "none" : out;
}

bool Log::has_scalar(const Series& s, std::string_view path) const {
  Scalar out;
  return locate(formats, *s.format, path, 0, out, 0);
}

Scalar Log::scalar(const Series& s, std::string_view path) const {
  Scalar out;
  if (!locate(formats, *s.format, path, 0, out, 0))
    throw InputError(name, 0, 0,
                     "topic " + s.topic + "[" + std::to_string(s.instance) + "] has no number " +
                         shown(path) + "; it has: " + field_list(s));
  out.name = std::string(path);
  return out;
}

double Log::value(std::size_t row, const Scalar& s) const {
  const char* p = bytes.data() + row + s.offset;
  const std::size_t n = size_of(s.type);
  const std::uint64_t u = load_unsigned(p, n);
  switch (s.type) {
    case Type::Int8:
      return static_cast<std::int8_t>(u);
    case Type::Int16:
      return static_cast<std::int16_t>(u);
    case Type::Int32:
      return static_cast<std::int32_t>(u);
    case Type::Int64:
      return static_cast<double>(static_cast<std::int64_t>(u));
    case Type::Float:
      return std::bit_cast<float>(static_cast<std::uint32_t>(u));
    case Type::Double:
      return std::bit_cast<double>(u);
    case Type::Bool:
      return u != 0 ? 1.0 : 0.0;
    default:
      return static_cast<double>(u);
  }
}

std::vector<std::uint64_t> Log::timestamps_us(const Series& s) const {
  const Scalar t = scalar(s, "timestamp");
  unsigned bits = 64;
  std::uint64_t unit = 1;
  switch (t.type) {
    case Type::UInt64:
      break;
    case Type::UInt32:
      bits = 32;
      break;
    case Type::UInt16:
      bits = 16;
      break;
    case Type::UInt8:
      bits = 8;
      unit = 1000;  // the spec: a uint8_t timestamp counts milliseconds
      break;
    default:
      throw InputError(name, 0, 0,
                       "topic " + s.topic +
                           "'s timestamp is not uint64_t, uint32_t, uint16_t or "
                           "uint8_t, as the spec asks");
  }
  std::vector<std::uint64_t> out;
  out.reserve(s.rows.size());
  std::uint64_t wraps = 0, previous = 0;
  for (std::size_t row : s.rows) {
    const std::uint64_t raw = load_unsigned(bytes.data() + row + t.offset, size_of(t.type));
    if (bits < 64 && !out.empty() && raw < previous) wraps += std::uint64_t{1} << bits;
    previous = raw;
    out.push_back((raw + wraps) * unit);
  }
  return out;
}

std::string Log::field_list(const Series& s, std::size_t limit) const {
  std::vector<std::string> names;
  std::size_t more = 0;
  list_fields(formats, *s.format, "", limit, 0, names, more);
  std::string out;
  for (const std::string& n : names)
    out += (out.empty() ? "" : ", ") + n;
  if (more) out += ", and " + std::to_string(more) + " more";
  return out;
}

std::string topic_table(const Log& log) {
  std::string out = log.name + ": ULog version " + std::to_string(log.version) + ", " +
                    std::to_string(log.series.size()) + " logged topic instances";
  for (const auto& [key, value] : log.info)
    if (key == "sys_name" || key == "ver_hw" || key == "ver_sw")
      out += "; " + key + " " + shown(value);
  out += "\n";
  char line[160];
  std::snprintf(line, sizeof line, "  %-40s %8s %12s %12s\n", "topic[instance]", "rows",
                "first [s]", "last [s]");
  out += line;
  for (const Series& s : log.series) {
    std::string span = "           -            -";
    try {
      const std::vector<std::uint64_t> t = log.timestamps_us(s);
      if (!t.empty()) {
        std::snprintf(line, sizeof line, "%12.6f %12.6f", static_cast<double>(t.front()) * 1e-6,
                      static_cast<double>(t.back()) * 1e-6);
        span = line;
      }
    } catch (const InputError&) {
      span = "  (no timestamp field)";
    }
    const std::string topic = s.topic + "[" + std::to_string(s.instance) + "]";
    std::snprintf(line, sizeof line, "  %-40s %8zu ", topic.c_str(), s.rows.size());
    out += line + span + "\n    fields: " + log.field_list(s) + "\n";
  }
  out += "  dropouts: " + std::to_string(log.dropouts) + ", " + std::to_string(log.dropout_ms) +
         " ms in all; logged strings: " + std::to_string(log.logged_strings);
  if (log.appended_parts) out += "; appended data parts: " + std::to_string(log.appended_parts);
  if (!log.cut_at.empty())
    out += "; messages cut short and discarded: " + std::to_string(log.cut_at.size());
  return out + "\n";
}

}  // namespace tsp::ulog
