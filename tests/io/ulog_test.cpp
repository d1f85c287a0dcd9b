// The ULog reader on files written here by a small writer of the test's own
// (from the spec's message layouts), checked value for value against what
// was written, and on the real PX4 log of ../shared/data/real (skipped when
// absent), checked against a walk of its messages done here.
#include "io/ulog.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "../support/test_paths.hpp"
#include "core/error.hpp"
#include "io/log_formats.hpp"
#include "io/read_file.hpp"

namespace tsp {
namespace {

// Little-endian bytes of `v`, whatever the host.
template <typename T>
void put(std::string& out, T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

// One ULog file, message by message, as the spec lays them out.
class UlogWriter {
 public:
  UlogWriter() {
    bytes.append("ULog\x01\x12\x35", 7);
    bytes += char(1);  // version
    put<std::uint64_t>(bytes, 123456);
  }
  void message(char type, const std::string& body) {
    put<std::uint16_t>(bytes, static_cast<std::uint16_t>(body.size()));
    bytes += type;
    bytes += body;
  }
  // 'B' with the appended-data bit and one offset, patched by set_appended.
  void flag_bits(bool appended) {
    std::string b(40, '\0');
    if (appended) b[8] = 1;
    flag_at_ = bytes.size() + 3 + 16;
    message('B', b);
  }
  void set_appended(std::uint64_t offset) {
    std::string o;
    put(o, offset);
    bytes.replace(flag_at_, 8, o);
  }
  void info(const std::string& key, const std::string& value) {
    message('I', std::string(1, char(key.size())) + key + value);
  }
  void add(std::uint8_t instance, std::uint16_t msg_id, const std::string& topic) {
    std::string b(1, char(instance));
    put(b, msg_id);
    message('A', b + topic);
  }
  void data(std::uint16_t msg_id, const std::string& row) {
    std::string b;
    put(b, msg_id);
    message('D', b + row);
  }
  void dropout(std::uint16_t ms) {
    std::string b;
    put(b, ms);
    message('O', b);
  }
  void logged(const std::string& text) {
    std::string b(1, '6');
    put<std::uint64_t>(b, 5);
    message('L', b + text);
  }
  std::string bytes;

 private:
  std::size_t flag_at_ = 0;
};

// A local position as the test writes it: the format below, packed.
struct Position {
  std::uint64_t t_us;
  float x, y, z;
  bool xy_valid = true;
  float quality1 = 0.5f;  // samples[1].quality
};

// A nested type with its own padding, an array, padding that a data message
// leaves off at the end (the spec: trailing padding is not logged).
const char* kSample = "pos_sample:float quality;uint8_t[3] _padding0;";
const char* kPosition =
    "vehicle_local_position:uint64_t timestamp;float x;float y;float z;float[2] delta_xy;"
    "bool xy_valid;bool z_valid;pos_sample[2] samples;uint8_t[6] _padding0;";
constexpr std::size_t kPositionLogged = 44;  // 50 bytes less the 6 of trailing padding

std::string position_row(const Position& p) {
  std::string r;
  put(r, p.t_us);
  put(r, p.x);
  put(r, p.y);
  put(r, p.z);
  put(r, 0.25f);  // delta_xy[0]
  put(r, -0.75f);
  r += char(p.xy_valid);
  r += char(1);  // z_valid
  put(r, 9.0f);  // samples[0].quality
  r.append(3, '\x7f');
  put(r, p.quality1);
  r.append(3, '\x7f');
  EXPECT_EQ(r.size(), kPositionLogged);
  return r;
}

const std::vector<Position> kFirst = {{1000000, 1.5f, -2.25f, 3.0f},
                                      {1100000, 1.75f, -2.0f, 3.25f, true, 0.125f},
                                      {1200000, 2.0f, -1.75f, 3.5f},
                                      {1300000, 0.0f, 0.0f, 0.0f, false}};
const std::vector<Position> kSecond = {{1050000, 10.0f, 20.0f, -5.0f},
                                       {1150000, 11.0f, 21.0f, -6.0f}};

// Two instances of the local position, a second topic, a repeated row, a
// dropout and a logged string.
std::string sample_file() {
  UlogWriter w;
  w.flag_bits(false);
  w.info("char[3] sys_name", "PX4");
  w.message('F', kPosition);  // used before its nested type is defined: the spec allows it
  w.message('F', kSample);
  w.message('F', "sensor_baro:uint64_t timestamp;float pressure;");
  w.add(0, 0, "vehicle_local_position");
  w.add(1, 1, "vehicle_local_position");
  w.add(0, 2, "sensor_baro");
  w.data(0, position_row(kFirst[0]));
  w.data(1, position_row(kSecond[0]));
  w.data(0, position_row(kFirst[1]));
  w.data(0, position_row(kFirst[1]));  // the logger wrote it twice
  w.dropout(50);
  w.logged("[logger] dropout");
  w.data(1, position_row(kSecond[1]));
  w.data(0, position_row(kFirst[2]));
  w.data(0, position_row(kFirst[3]));
  return w.bytes;
}

LogReadOptions ulog_options(std::string topic, unsigned instance,
                            std::vector<std::string> fields = {}) {
  LogReadOptions o;
  o.ulog = {std::move(topic), instance, std::move(fields)};
  return o;
}

std::string error_of(const std::string& bytes, const LogReadOptions& options = {}) {
  try {
    parse_log(bytes, "t.ulg", options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool has_note(const PositionLog& log, const std::string& piece) {
  for (const std::string& n : log.notes)
    if (n.find(piece) != std::string::npos) return true;
  return false;
}

TEST(Ulog, TheDefaultIsTheLocalPositionTurnedFromNedToEnu) {
  const PositionLog log = parse_log(sample_file(), "t.ulg");
  ASSERT_EQ(log.rows.size(), 4u);  // the repeated row dropped
  ASSERT_EQ(log.up.size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(log.rows[i].t, static_cast<double>(kFirst[i].t_us) * 1e-6);
    EXPECT_TRUE(log.rows[i].has_position);
    EXPECT_EQ(log.rows[i].z, Vec2(kFirst[i].y, kFirst[i].x));  // pe = y (east), pn = x (north)
    EXPECT_EQ(log.up[i], -static_cast<double>(kFirst[i].z));   // pu = -z (z is down)
  }
  EXPECT_FALSE(log.rows[3].has_position);  // xy_valid false: a gap row, not dropped
  EXPECT_EQ(log.rows[3].t, 1.3);
  EXPECT_EQ(log.notes.front(),
            "read as ULog topic vehicle_local_position[0]: NED x,y,z -> ENU (pe = y, pn = x, "
            "pu = -z); instances 1 too (--ulog-topic NAME:INSTANCE)");
  EXPECT_TRUE(has_note(log, "ULog dropouts: 1, 50 ms in all"));
  EXPECT_TRUE(has_note(log, "1 rows with xy_valid false: gap rows"));
  EXPECT_TRUE(has_note(log, "1 rows repeated byte for byte at the same timestamp: dropped"));
}

TEST(Ulog, AnotherInstanceAndNamedFieldsAreReadAsGiven) {
  const PositionLog second =
      parse_log(sample_file(), "t.ulg", ulog_options("vehicle_local_position", 1));
  ASSERT_EQ(second.rows.size(), 2u);
  EXPECT_EQ(second.rows[1].z, Vec2(21.0, 11.0));
  EXPECT_EQ(second.up[1], 6.0);

  // A nested array element and a negated array element, no up.
  const PositionLog named =
      parse_log(sample_file(), "t.ulg",
                ulog_options("vehicle_local_position", 0, {"samples[1].quality", "-delta_xy[1]"}));
  ASSERT_EQ(named.rows.size(), 4u);
  EXPECT_EQ(named.rows[1].z, Vec2(0.125, 0.75));
  EXPECT_TRUE(named.rows[3].has_position);  // xy_valid is about x and y, not read here
  EXPECT_TRUE(named.up.empty());
  EXPECT_EQ(named.notes.front().substr(0, 84),
            "read as ULog topic vehicle_local_position[0]: pe = samples[1].quality, pn = -delta_x");

  EXPECT_EQ(error_of(sample_file(), ulog_options("sensor_baro", 0, {"pressure", "pressure"})),
            "t.ulg: topic sensor_baro[0] has no rows");
}

TEST(Ulog, AnUnknownTopicOrFieldNamesTheOnesThatExist) {
  EXPECT_EQ(error_of(sample_file(), ulog_options("vehicle_gps_position", 0)),
            "t.ulg: no topic vehicle_gps_position[0] in the log (--ulog-topic NAME[:INSTANCE]); "
            "it has: vehicle_local_position[0], vehicle_local_position[1], sensor_baro[0]");
  EXPECT_EQ(error_of(sample_file(), ulog_options("vehicle_local_position", 2)).substr(0, 47),
            "t.ulg: no topic vehicle_local_position[2] in th");
  EXPECT_EQ(
      error_of(sample_file(), ulog_options("vehicle_local_position", 0, {"lat", "x"})),
      "t.ulg: topic vehicle_local_position[0] has no number 'lat'; it has: timestamp, x, y, z, "
      "delta_xy[2], xy_valid, z_valid, samples[2].quality");
  // An array wants its index, and a nested type its field.
  EXPECT_NE(error_of(sample_file(), ulog_options("vehicle_local_position", 0, {"delta_xy", "x"})),
            "");
  EXPECT_NE(error_of(sample_file(), ulog_options("vehicle_local_position", 0, {"samples[1]", "x"})),
            "");
  EXPECT_NE(
      error_of(sample_file(), ulog_options("vehicle_local_position", 0, {"delta_xy[2]", "x"})), "");
}

TEST(Ulog, TheParserSeesEveryMessage) {
  const std::string bytes = sample_file();
  const ulog::Log log = ulog::parse(bytes, "t.ulg");
  EXPECT_EQ(log.version, 1u);
  EXPECT_EQ(log.start_us, 123456u);
  ASSERT_EQ(log.series.size(), 3u);
  EXPECT_EQ(log.series[0].rows.size(), 5u);  // the repeat is still there
  EXPECT_EQ(log.series[1].rows.size(), 2u);
  EXPECT_EQ(log.series[2].rows.size(), 0u);
  EXPECT_EQ(log.dropouts, 1u);
  EXPECT_EQ(log.dropout_ms, 50u);
  EXPECT_EQ(log.logged_strings, 1u);
  ASSERT_EQ(log.info.size(), 1u);
  EXPECT_EQ(log.info[0], (std::pair<std::string, std::string>{"sys_name", "PX4"}));
  const ulog::MessageFormat& f = *log.series[0].format;
  EXPECT_EQ(f.size, 50u);
  EXPECT_EQ(f.trailing_padding, 6u);
  const ulog::Scalar q = log.scalar(log.series[0], "samples[1].quality");
  EXPECT_EQ(q.offset, 37u);  // 30 bytes before samples, then one 7-byte pos_sample
  EXPECT_EQ(log.value(log.series[0].rows[1], q), 0.125);
  const std::string table = ulog::topic_table(log);
  EXPECT_NE(table.find("vehicle_local_position[1]"), std::string::npos);
  EXPECT_NE(table.find("dropouts: 1, 50 ms in all"), std::string::npos);
}

TEST(Ulog, TimeThatDoesNotIncreaseIsRefusedWithItsByte) {
  UlogWriter w;
  w.message('F', kSample);
  w.message('F', kPosition);
  w.add(0, 0, "vehicle_local_position");
  const std::size_t first = w.bytes.size() + 3 + 2;
  w.data(0, position_row(kFirst[1]));
  const std::size_t second = w.bytes.size() + 3 + 2;
  w.data(0, position_row(kFirst[0]));
  EXPECT_EQ(error_of(w.bytes),
            "t.ulg: at byte " + std::to_string(second) +
                ": vehicle_local_position[0] time 1.000000 s does not increase from the row at "
                "byte " +
                std::to_string(first) + " (1.100000 s); timestamps must strictly increase");
}

TEST(Ulog, AppendedDataIsReadOnAndTheMessageItCutsIsDiscarded) {
  UlogWriter w;
  w.flag_bits(true);
  w.message('F', kSample);
  w.message('F', kPosition);
  w.add(0, 0, "vehicle_local_position");
  w.data(0, position_row(kFirst[0]));
  w.data(0, position_row(kFirst[1]));
  w.bytes.resize(w.bytes.size() - 10);  // the log stopped inside this message
  w.set_appended(w.bytes.size());
  w.data(0, position_row(kFirst[2]));  // appended, as a crash dump would be
  const PositionLog log = parse_log(w.bytes, "t.ulg");
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_EQ(log.rows[0].z, Vec2(kFirst[0].y, kFirst[0].x));
  EXPECT_EQ(log.rows[1].z, Vec2(kFirst[2].y, kFirst[2].x));
  EXPECT_TRUE(has_note(log, "ULog appended data: 1 parts"));
  EXPECT_TRUE(has_note(log, "1 messages cut short"));
}

TEST(Ulog, HostileFilesAreOneLineErrors) {
  const auto with = [](const std::string& format_text, bool subscribe = true) {
    UlogWriter w;
    w.message('F', format_text);
    if (subscribe) w.add(0, 0, format_text.substr(0, format_text.find(':')));
    return w.bytes;
  };
  EXPECT_NE(error_of(with("a:float[99999] x;")).find("array length"), std::string::npos);
  EXPECT_NE(error_of(with("a:uint64_t timestamp;a inner;")).find("contains itself"),
            std::string::npos);
  EXPECT_NE(error_of(with("a:uint64_t timestamp;b inner;")).find("neither a basic type"),
            std::string::npos);
  EXPECT_NE(error_of(with("a:float[60000] x;float[60000] y;")).find("larger than"),
            std::string::npos);
  EXPECT_NE(error_of(with("no colon")).find("is not 'name:type field;...'"), std::string::npos);
  // Data of an id nobody subscribed.
  UlogWriter w;
  w.message('F', "a:uint64_t timestamp;");
  w.add(0, 0, "a");
  w.data(7, std::string(8, '\0'));
  EXPECT_NE(error_of(w.bytes).find("msg_id 7, which no subscription"), std::string::npos);
  // An incompatible flag this reader does not know: refused, as the spec says.
  UlogWriter flags;
  flags.flag_bits(false);
  flags.bytes[16 + 3 + 8] = 2;
  EXPECT_NE(error_of(flags.bytes).find("incompatible flag bits"), std::string::npos);
}

TEST(Ulog, EveryTruncationIsReadAsFarAsItGoesOrIsOneLineError) {
  const std::string full = sample_file();
  const PositionLog whole = parse_log(full, "t.ulg");
  for (std::size_t n = 0; n < full.size(); ++n) {
    const std::string cut = full.substr(0, n);
    try {
      const PositionLog log = parse_log(cut, "t.ulg", {{}, "ulog"});
      // The spec: a message cut short is discarded; the rows before it stay.
      ASSERT_LE(log.rows.size(), whole.rows.size()) << n;
      for (std::size_t i = 0; i < log.rows.size(); ++i)
        ASSERT_EQ(log.rows[i].t, whole.rows[i].t) << n;
    } catch (const InputError& e) {
      const std::string what = e.what();
      ASSERT_EQ(what.find('\n'), std::string::npos) << n;
      ASSERT_EQ(what.rfind("t.ulg: ", 0), 0u) << n << ": " << what;
    }
  }
}

// Every byte of a small file set to 0x00, 0x7f and 0xff in turn: a log
// read or one line of error, never a crash (sizes, ids, names, flags).
TEST(Ulog, EveryByteChangedIsReadOrOneLineError) {
  UlogWriter w;
  w.flag_bits(true);
  w.message('F', kSample);
  w.message('F', kPosition);
  w.add(0, 0, "vehicle_local_position");
  w.data(0, position_row(kFirst[0]));
  w.set_appended(w.bytes.size());
  w.data(0, position_row(kFirst[1]));
  const std::string full = w.bytes;
  for (std::size_t i = 0; i < full.size(); ++i)
    for (char c : {'\x00', '\x7f', '\xff'}) {
      std::string changed = full;
      changed[i] = c;
      try {
        parse_log(changed, "t.ulg", {{}, "ulog"});
      } catch (const InputError& e) {
        ASSERT_EQ(std::string(e.what()).find('\n'), std::string::npos) << i;
      }
    }
}

TEST(Ulog, TheMagicIsWhatRecognisesIt) {
  const UlogFormat format;
  EXPECT_TRUE(format.recognises(sample_file()));
  std::string wrong = sample_file();
  wrong[5] = 0x13;
  EXPECT_FALSE(format.recognises(wrong));
  EXPECT_FALSE(format.recognises("t,pe,pn\n0,1,2\n"));
  EXPECT_EQ(error_of(wrong, {{}, "ulog"}),
            "t.ulg: not a ULog file (it does not begin with 'ULog' 01 12 35)");
}

TEST(Ulog, TopicAndFieldOptionsReadBackTheirText) {
  UlogSelection s;
  set_ulog_topic(s, "distance_sensor:2");
  EXPECT_EQ(s.topic, "distance_sensor");
  EXPECT_EQ(s.instance, 2u);
  EXPECT_EQ(ulog_topic_text(s), "distance_sensor:2");
  set_ulog_topic(s, "vehicle_gps_position");
  EXPECT_EQ(s.instance, 0u);
  set_ulog_fields(s, "lon,lat");
  EXPECT_EQ(s.fields, (std::vector<std::string>{"lon", "lat"}));
  EXPECT_EQ(ulog_fields_text(s), "lon,lat");
  EXPECT_THROW(set_ulog_topic(s, "x:300"), ConfigError);
  EXPECT_THROW(set_ulog_topic(s, ":1"), ConfigError);
  EXPECT_THROW(set_ulog_fields(s, "x"), ConfigError);
  EXPECT_THROW(set_ulog_fields(s, "x,y,z,w"), ConfigError);
  EXPECT_THROW(set_ulog_fields(s, "x,,z"), ConfigError);
}

// ---------------------------------------------------------------- real log

// A walk of the file's messages written here, apart from the reader: the
// msg_id 'A' gives vehicle_local_position instance 0, its 'D' rows counted
// and the first one's timestamp (its first field in this log) taken.
struct Walk {
  std::size_t rows = 0, dropouts = 0;
  std::uint64_t first_us = 0;
};
Walk walk(const std::string& bytes) {
  Walk w;
  int id = -1;
  for (std::size_t pos = 16; pos + 3 <= bytes.size();) {
    const std::size_t size = static_cast<unsigned char>(bytes[pos]) |
                             static_cast<std::size_t>(static_cast<unsigned char>(bytes[pos + 1]))
                                 << 8;
    const char type = bytes[pos + 2];
    const std::string body = bytes.substr(pos + 3, size);
    pos += 3 + size;
    if (type == 'A' && body.substr(3) == "vehicle_local_position" && body[0] == 0)
      id = static_cast<unsigned char>(body[1]) | static_cast<unsigned char>(body[2]) << 8;
    if (type == 'O') ++w.dropouts;
    if (type != 'D' || id < 0 ||
        (static_cast<unsigned char>(body[0]) | static_cast<unsigned char>(body[1]) << 8) != id)
      continue;
    if (w.rows++ == 0)
      for (int k = 7; k >= 0; --k)
        w.first_us = (w.first_us << 8) | static_cast<unsigned char>(body[2 + k]);
  }
  return w;
}

TEST(Ulog, TheRealPx4LogReads) {
  const std::string path = std::string(TSP_REAL_DATA_DIR) + "/px4-ulog/sample.ulg";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  const std::string bytes = read_file(path);
  const PositionLog log = read_log(path);
  const Walk w = walk(bytes);
  // pyulog's own listing of this file (its test/sample_info.txt) says 678
  // rows and 4 dropouts too.
  EXPECT_EQ(w.rows, 678u);
  ASSERT_EQ(log.rows.size(), w.rows);
  EXPECT_EQ(log.rows.front().t, static_cast<double>(w.first_us) * 1e-6);
  for (std::size_t i = 1; i < log.rows.size(); ++i)
    ASSERT_GT(log.rows[i].t, log.rows[i - 1].t);
  EXPECT_GT(log.rows.back().t - log.rows.front().t, 68.0);  // pyulog: 0:01:08
  EXPECT_TRUE(has_note(log, "ULog dropouts: " + std::to_string(w.dropouts) + ", "));
  EXPECT_EQ(w.dropouts, 4u);
  const ulog::Log ul = ulog::parse(bytes, path);
  std::size_t with_rows = 0;
  for (const ulog::Series& s : ul.series)
    with_rows += !s.rows.empty();
  EXPECT_EQ(with_rows, 15u);  // pyulog lists 15 topics with data
}

// ------------------------------------------------------- GPS fixes (geodetic)

// WGS84's radii of curvature at latitude `lat` [deg]: the tangent plane the
// fixes below are checked against (good to a few mm over 100 m).
constexpr double kWgsA = 6378137.0, kWgsE2 = (2 - 1 / 298.257223563) / 298.257223563;
constexpr double kRad = 3.14159265358979323846 / 180;
double meridian_radius(double lat) {
  const double s = std::sin(lat * kRad);
  return kWgsA * (1 - kWgsE2) / std::pow(1 - kWgsE2 * s * s, 1.5);
}
double normal_radius(double lat) {
  const double s = std::sin(lat * kRad);
  return kWgsA / std::sqrt(1 - kWgsE2 * s * s);
}

// sensor_gps as PX4 logged it up to v1.14: int32 lat, lon in 1e-7 degrees,
// alt and alt_ellipsoid in mm, fix_type (0, 1: none; 3: 3-D).
struct GpsFix {
  std::uint64_t t_us;
  std::int32_t lat, lon, alt_ellipsoid;
  std::uint8_t fix_type = 3;
};
const char* kGps =
    "sensor_gps:uint64_t timestamp;int32_t lat;int32_t lon;int32_t alt;int32_t alt_ellipsoid;"
    "uint8_t fix_type;uint8_t[3] _padding0;";

// The file, and the byte each fix's data starts at.
struct GpsFile {
  std::string bytes;
  std::vector<std::size_t> at;
};
GpsFile gps_file(const std::vector<GpsFix>& fixes) {
  UlogWriter w;
  w.flag_bits(false);
  w.message('F', kGps);
  w.add(0, 0, "sensor_gps");
  GpsFile f;
  for (const GpsFix& g : fixes) {
    std::string r;
    put(r, g.t_us);
    put(r, g.lat);
    put(r, g.lon);
    put(r, g.alt_ellipsoid - 50000);  // alt: above mean sea level, 50 m below the ellipsoid's
    put(r, g.alt_ellipsoid);
    r += static_cast<char>(g.fix_type);
    f.at.push_back(w.bytes.size() + 3 + 2);
    w.data(0, r);
  }
  f.bytes = w.bytes;
  return f;
}

// PX4's SITL home, then 9000e-7 degrees north (about 100 m), 10 m higher,
// a fix of type 0 (no fix), and 12000e-7 degrees east.
const std::vector<GpsFix> kFixes = {{1000000, 473977419, 85455938, 488000},
                                    {1200000, 473986419, 85455938, 498000},
                                    {1400000, 0, 0, 0, 0},
                                    {1600000, 473977419, 85467938, 488000}};

TEST(UlogGps, AGpsTopicIsReadAsDegreesIntoLocalMetresAroundItsFirstFix) {
  const GpsFile f = gps_file(kFixes);
  const PositionLog log = parse_log(f.bytes, "t.ulg", ulog_options("sensor_gps", 0));
  ASSERT_EQ(log.rows.size(), 4u);
  const double lat0 = 47.3977419, h0 = 488;
  EXPECT_NEAR(log.rows[0].z.norm(), 0, 1e-9);
  EXPECT_NEAR(log.up[0], 0, 1e-9);
  EXPECT_NEAR(log.rows[1].z.x(), 0, 3e-3);
  EXPECT_NEAR(log.rows[1].z.y(), (meridian_radius(lat0) + h0) * 0.0009 * kRad, 3e-3);
  EXPECT_NEAR(log.up[1], 10, 3e-3);  // alt_ellipsoid, not alt
  EXPECT_FALSE(log.rows[2].has_position);
  EXPECT_NEAR(log.rows[3].z.x(), (normal_radius(lat0) + h0) * std::cos(lat0 * kRad) * 0.0012 * kRad,
              3e-3);
  EXPECT_NEAR(log.rows[3].z.y(), 0, 3e-3);
  EXPECT_EQ(log.geodetic_origin, (std::vector<double>{47.3977419, 8.5455938, 488}));
  EXPECT_TRUE(has_note(log,
                       "read as ULog topic sensor_gps[0]: lon = lon, lat = lat, alt = "
                       "alt_ellipsoid (1e-7 degrees, mm)"));
  EXPECT_TRUE(has_note(log, "1 rows with fix_type below 2: gap rows"));
  EXPECT_TRUE(has_note(log,
                       "ULog fields lon,lat,alt_ellipsoid (degrees, WGS84) -> local "
                       "east-north-up metres around the first fix (t = 1 s) "
                       "47.3977419,8.5455938,488 (LAT,LON,ALT; --origin to choose)"));
}

TEST(UlogGps, NamedFieldsAndAGivenOrigin) {
  LogReadOptions o = ulog_options("sensor_gps", 0, {"lon", "lat"});
  o.columns.origin = GeodeticOrigin{47.3986419, 8.5455938, 0, true};
  const PositionLog log = parse_log(gps_file(kFixes).bytes, "t.ulg", o);
  EXPECT_TRUE(log.up.empty());
  EXPECT_NEAR(log.rows[1].z.norm(), 0, 1e-9);  // the origin is the second fix
  EXPECT_NEAR(log.rows[0].z.y(), -meridian_radius(47.3977419) * 0.0009 * kRad, 3e-3);
  EXPECT_EQ(log.geodetic_origin, (std::vector<double>{47.3986419, 8.5455938, 0}));
}

TEST(UlogGps, DoublesInDegreesAsNewerPx4LogsThem) {
  UlogWriter w;
  w.flag_bits(false);
  w.message('F',
            "sensor_gps:uint64_t timestamp;double latitude_deg;double longitude_deg;"
            "double altitude_msl_m;double altitude_ellipsoid_m;uint8_t fix_type;");
  w.add(0, 0, "sensor_gps");
  for (const auto& [t, lat, h] : {std::tuple{1000000ull, 10.0, 30.0}, {2000000ull, 10.001, 35.0}}) {
    std::string r;
    put<std::uint64_t>(r, t);
    put(r, lat);
    put(r, 20.0);
    put(r, h - 1);
    put(r, h);
    r += char(3);
    w.data(0, r);
  }
  const PositionLog log = parse_log(w.bytes, "t.ulg", ulog_options("sensor_gps", 0));
  EXPECT_NEAR(log.rows[1].z.y(), (meridian_radius(10) + 30) * 0.001 * kRad, 0.02);
  EXPECT_NEAR(log.up[1], 5, 0.02);
  EXPECT_TRUE(has_note(log, "lon = longitude_deg, lat = latitude_deg, alt = altitude_ellipsoid_m"));
}

TEST(UlogGps, DegreesOutOfRangeOrTurnedRoundAreOneLineErrors) {
  std::vector<GpsFix> bad = kFixes;
  bad[1].lat = 910000000;  // 91 degrees
  const GpsFile f = gps_file(bad);
  EXPECT_EQ(error_of(f.bytes, ulog_options("sensor_gps", 0)),
            "t.ulg: at byte " + std::to_string(f.at[1]) +
                ": latitude 91 is outside [-90, 90] degrees (sensor_gps[0] fields lon,lat)");
  bad = kFixes;
  bad[3].lon = -1810000000;  // -181 degrees
  const GpsFile g = gps_file(bad);
  EXPECT_EQ(error_of(g.bytes, ulog_options("sensor_gps", 0)),
            "t.ulg: at byte " + std::to_string(g.at[3]) +
                ": longitude -181 is outside [-180, 180] (or [0, 360]) degrees (sensor_gps[0] "
                "fields lon,lat)");
  const std::string turned =
      ": latitude and longitude are read as lon,lat[,alt] (east, north, up; not negated), e.g. "
      "--ulog-fields lon,lat,alt_ellipsoid";
  EXPECT_EQ(error_of(f.bytes, ulog_options("sensor_gps", 0, {"lat", "lon"})),
            "t.ulg: ulog-fields lat,lon" + turned);
  EXPECT_EQ(error_of(f.bytes, ulog_options("sensor_gps", 0, {"lon", "-lat"})),
            "t.ulg: ulog-fields lon,-lat" + turned);
}

}  // namespace
}  // namespace tsp
