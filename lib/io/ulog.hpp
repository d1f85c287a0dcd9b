#pragma once
// PX4 ULog, read from PX4's published format description (docs.px4.io,
// "ULog File Format"); no Debian package reads ULog, so the reader is ours.
// A 16-byte header (magic "ULog" 01 12 35, version, start time in us), then
// messages of a 3-byte header (uint16 size, uint8 type): the definitions
// ('B' flag bits, 'F' formats, 'I'/'M' info, 'P'/'Q' parameters), then the
// data ('A' subscribes a format as msg_id for one instance, 'D' one row of
// it, 'O' a dropout, 'L'/'C' logged strings, 'S' sync), little-endian.
//
//   const ulog::Log log = ulog::parse(bytes, "flight.ulg");    // InputError
//   const ulog::Series* s = log.find("vehicle_local_position", 0);
//   const ulog::Scalar x = log.scalar(*s, "x");                // InputError naming the fields
//   const std::vector<std::uint64_t> t = log.timestamps_us(*s);
//   for (std::size_t i = 0; i < t.size(); ++i) use(t[i], log.value(s->rows[i], x));
//
// Every length is checked against the bytes left, so a truncated or hostile
// file is one InputError "file: at byte N: ...", never a crash or a huge
// allocation. As the spec asks, a message cut off by the end of the file is
// discarded (and said so in `cut_at`), and so is one cut off by appended data.
// The common mistake: taking a row's bytes as the format's size; a data
// message may leave off the format's trailing _padding.

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace tsp::ulog {

enum class Type : unsigned char {
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Int64,
  UInt64,
  Float,
  Double,
  Bool,
  Char,
  Nested  ///< another format, by name
};

/// One field of a format message: `type name` or `type[count] name`.
struct Field {
  std::string type_name;  ///< "float", "uint64_t", or a nested format's name
  Type type = Type::UInt8;
  std::size_t count = 1;  ///< array length; 1 and is_array false for one value
  bool is_array = false;
  std::string name;
  std::size_t offset = 0;  ///< bytes into the format's data, once resolved
  bool is_padding() const { return name.rfind("_padding", 0) == 0; }
};

/// A format message ('F'): a name and its fields, packed without alignment.
struct MessageFormat {
  std::string name;
  std::vector<Field> fields;
  std::size_t at = 0;  ///< byte offset of its 'F' message
  // Set by resolving (the first subscription): sizes follow nested formats.
  bool resolved = false;
  std::size_t size = 0;              ///< bytes, every padding included
  std::size_t trailing_padding = 0;  ///< bytes a data message may leave off
};

/// A number inside a row: where it is and how it is stored.
struct Scalar {
  Type type = Type::UInt8;
  std::size_t offset = 0;
  std::string name;  ///< the path it was found by ("x", "q[2]", "est.states[3]")
};

/// One logged instance of a topic: every row of it, as the byte offset of
/// its data in the file, in file order (subscriptions with the same name and
/// instance are one series).
struct Series {
  std::string topic;
  unsigned instance = 0;
  const MessageFormat* format = nullptr;
  std::vector<std::size_t> rows;
  std::size_t subscribed_at = 0;  ///< byte offset of its first 'A' message
};

struct Log {
  std::string name;        ///< the file, for messages
  std::string_view bytes;  ///< the file's content; must outlive the Log
  unsigned version = 0;
  std::uint64_t start_us = 0;  ///< the header's timestamp
  std::map<std::string, MessageFormat> formats;
  std::vector<Series> series;  ///< in order of first subscription
  /// The char[] info messages: sys_name, ver_hw, ver_sw, ...
  std::vector<std::pair<std::string, std::string>> info;
  std::size_t dropouts = 0;          ///< 'O' messages
  std::uint64_t dropout_ms = 0;      ///< their total duration
  std::size_t logged_strings = 0;    ///< 'L' and 'C' messages
  std::size_t unknown_messages = 0;  ///< of a type the spec does not name (ignored, as it says)
  std::size_t appended_parts = 0;    ///< appended-data offsets in the 'B' message
  std::vector<std::size_t> cut_at;   ///< messages cut off by appended data or the file's end

  /// The series of `topic` and `instance`, or nullptr.
  const Series* find(std::string_view topic, unsigned instance) const;
  /// "vehicle_local_position[0], sensor_combined[0], ..." for messages.
  std::string series_list() const;

  /// The number at `path` in `s`'s rows: a field ("x"), an array element
  /// ("q[2]"), a nested format's field ("est.states[3]"). Throws InputError
  /// naming the topic's numbers when there is none (char and padding are not).
  Scalar scalar(const Series& s, std::string_view path) const;
  /// True when `path` names a number of `s` (as scalar() would find).
  bool has_scalar(const Series& s, std::string_view path) const;
  /// The value at `s` in the row whose data starts at byte `row`.
  double value(std::size_t row, const Scalar& s) const;
  /// Each row's timestamp in microseconds, wrap-arounds of a narrower
  /// timestamp unwrapped over the rows before (uint8_t counts milliseconds).
  std::vector<std::uint64_t> timestamps_us(const Series& s) const;
  /// The numbers of `s`'s format as the paths scalar() takes, arrays as
  /// "q[4]"; cut after `limit` names ("..., and N more").
  std::string field_list(const Series& s, std::size_t limit = 200) const;
};

/// True when `bytes` start with the ULog magic.
bool is_ulog(std::string_view bytes);

/// Reads `bytes` (the file `name`). Throws InputError "name: at byte N: ..."
/// for a wrong magic, a message that breaks the format, an unknown
/// incompatible flag, a format that cannot be resolved, or data of an
/// unsubscribed id; the file ending inside its definitions is an error too.
Log parse(std::string_view bytes, const std::string& name);

/// The --list-topics table: per series its instance, rows, time span and
/// numbers, then the dropouts.
std::string topic_table(const Log& log);

}  // namespace tsp::ulog
