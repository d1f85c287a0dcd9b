#include "vision/external_detections.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <string_view>
#include <utility>

#include "core/error.hpp"
#include "io/csv_reader.hpp"
#include "io/number_list.hpp"
#include "vision/input_text.hpp"

namespace tsp::vision {

namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Frame numbers beyond this (55 hours at 25 fps) are refused: a run without
// a video holds a sighting (80 bytes) for every frame up to the last
// number, so this bounds its memory (400 MB) whatever the file says.
constexpr long long kMaxFrame = 5'000'000;
// Pixel coordinates beyond this are no frame's.
constexpr double kMaxPixel = 1e6;

std::string quoted(std::string_view s) {
  return "'" + std::string(s.substr(0, 40)) + (s.size() > 40 ? "...'" : "'");
}

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// A whole number option ("3"), in the number grammar of every input.
long long whole_option(const std::string& option, const std::string& text, long long least) {
  const double x = number_list(option, text, 1)[0];
  if (x != std::floor(x) || std::fabs(x) > 1e15)
    throw ConfigError(option + ": expected a whole number, got '" + text + "'");
  if (x < double(least))
    throw ConfigError(option + ": must be " + std::to_string(least) + " or more, got '" + text +
                      "'");
  return (long long)x;
}

cv::Size frame_size_option(const std::string& text) {
  const std::size_t x = text.find_first_of("xX");
  auto side = [&](std::string_view s) {
    double v = 0;
    if (parse_number(tsp::detail::trim(s), v) != NumberParse::Ok || v != std::floor(v) ||
        !(v >= 1 && v <= 100000))
      throw ConfigError("frame-size: expected WxH in whole pixels (640x480), got '" + text + "'");
    return int(v);
  };
  if (x == std::string::npos)
    throw ConfigError("frame-size: expected WxH in whole pixels (640x480), got '" + text + "'");
  return {side(std::string_view(text).substr(0, x)), side(std::string_view(text).substr(x + 1))};
}

// A cell that must be a whole number (a frame, an id, a class).
long long whole_cell(const CsvReader& csv, std::size_t i, std::string_view what) {
  const double x = csv.number(i, what);
  if (x != std::floor(x))
    csv.fail(i + 1,
             "expected a whole number for " + std::string(what) + ", got " + quoted(csv.cell(i)));
  if (std::fabs(x) > 1e15)
    csv.fail(i + 1, "expected a " + std::string(what) + " below 1e15, got " + quoted(csv.cell(i)));
  return (long long)x;
}

// The 0-based frame of the file's frame number `n`, or a failure at its cell.
std::size_t video_frame(const CsvReader& csv, std::size_t i, long long n, long long first) {
  if (n < first)
    csv.fail(i + 1, "frame " + std::to_string(n) + " is before the first frame, " +
                        std::to_string(first) + " (--detections-first-frame)");
  if (n - first > kMaxFrame)
    csv.fail(i + 1, "frame " + std::to_string(n) + " is beyond the " + std::to_string(kMaxFrame) +
                        " frames a run may have");
  return std::size_t(n - first);
}

double pixel_cell(const CsvReader& csv, std::size_t i, std::string_view what) {
  const double x = csv.number(i, what);
  if (!(std::fabs(x) <= kMaxPixel))
    csv.fail(i + 1, "expected a pixel coordinate for " + std::string(what) + " within +-1e6, got " +
                        quoted(csv.cell(i)));
  return x;
}

double positive_cell(const CsvReader& csv, std::size_t i, std::string_view what, double most) {
  const double x = csv.number(i, what);
  if (!(x > 0 && x <= most))
    csv.fail(i + 1, "expected a positive " + std::string(what) + " of at most " +
                        number_text(most) + ", got " + quoted(csv.cell(i)));
  return x;
}

// MOT challenge: frame,id,bb_left,bb_top,bb_width,bb_height,conf[,x,y,z or
// class,visibility], any row order (ground truth comes sorted by id).
void read_mot(const std::string& text, const ExternalSpec& spec, ExternalDetections& out) {
  CsvReader csv(text, out.name);
  static const char* const names[] = {"frame",    "id",        "bb_left", "bb_top",
                                      "bb_width", "bb_height", "conf"};
  while (csv.next()) {
    if (csv.size() < 7)
      csv.fail(csv.size() + 1, "expected " +
                                   std::string(names[std::min<std::size_t>(csv.size(), 6)]) +
                                   " (MOT: frame,id,bb_left,bb_top,bb_width,bb_height,conf)");
    const std::size_t frame = video_frame(csv, 0, whole_cell(csv, 0, "frame"), out.first_frame);
    const long long id = whole_cell(csv, 1, "id");
    const double left = pixel_cell(csv, 2, "bb_left"), top = pixel_cell(csv, 3, "bb_top");
    const double w = positive_cell(csv, 4, "bb_width", kMaxPixel);
    const double h = positive_cell(csv, 5, "bb_height", kMaxPixel);
    const double conf = csv.number(6, "conf");
    ++out.rows;
    if (spec.id && id != *spec.id) continue;
    // The box's pixels from bb_left (numbered from `origin`) over bb_width:
    // their middle, in pixels numbered from 0 at the top-left one's centre.
    ExternalBox b;
    b.frame = frame;
    b.u = left + w / 2 - out.origin - 0.5;
    b.v = top + h / 2 - out.origin - 0.5;
    b.w = w;
    b.h = h;
    b.score = conf == -1 ? kNaN : conf;  // -1: the file gives none
    b.line = csv.line();
    b.col = 3;
    out.boxes.push_back(b);
  }
}

// The frame number of a YOLO label file, NAME_<frame>.txt or <frame>.txt,
// and the NAME.
std::optional<std::pair<std::string, long long>> yolo_frame(const fs::path& p) {
  const std::string stem = p.stem().string();
  const std::size_t cut = stem.find_last_not_of("0123456789");
  const std::string digits = cut == std::string::npos ? stem : stem.substr(cut + 1);
  if (digits.empty() || digits.size() > 12) return std::nullopt;
  if (cut != std::string::npos && stem[cut] != '_') return std::nullopt;
  return std::pair{cut == std::string::npos ? std::string() : stem.substr(0, cut),
                   std::stoll(digits)};
}

// YOLO: a folder of per-frame files, "class cx cy w h [conf]" normalised.
void read_yolo(const ExternalSpec& spec, ExternalDetections& out) {
  std::map<long long, fs::path> files;  // by frame number
  std::optional<std::string> prefix;
  std::error_code ec;
  for (fs::directory_iterator it(spec.file, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    if (p.extension() != ".txt" || !it->is_regular_file()) continue;  // images beside them
    const auto named = yolo_frame(p);
    if (!named)
      throw InputError(p.string(), 0, 0,
                       "expected a YOLO label file named NAME_<frame>.txt or "
                       "<frame>.txt");
    if (prefix && *prefix != named->first)
      throw InputError(
          p.string(), 0, 0,
          "another video's labels: expected names " +
              (prefix->empty() ? std::string("<frame>.txt") : *prefix + "_<frame>.txt") +
              " as the others");
    prefix = named->first;
    const auto [at, fresh] = files.emplace(named->second, p);
    if (!fresh)
      throw InputError(p.string(), 0, 0,
                       "frame " + std::to_string(named->second) + " again (as " +
                           at->second.filename().string() + ")");
  }
  if (ec) throw InputError(out.name, 0, 0, "cannot be read: " + ec.message());
  if (files.empty())
    throw InputError(out.name, 0, 0, "no YOLO label files (NAME_<frame>.txt) in the folder");
  for (const auto& [number, path] : files) {
    const std::string name = path.string();
    if (number < out.first_frame)
      throw InputError(name, 0, 0,
                       "frame " + std::to_string(number) + " is before the first frame, " +
                           std::to_string(out.first_frame) + " (--detections-first-frame)");
    if (number - out.first_frame > kMaxFrame)
      throw InputError(name, 0, 0,
                       "frame " + std::to_string(number) + " is beyond the " +
                           std::to_string(kMaxFrame) + " frames a run may have");
    const std::string text = read_input_text(path);
    CsvReader csv(text, name, ' ');
    out.files.push_back(name);
    while (csv.next()) {
      if (csv.size() != 5 && csv.size() != 6)
        csv.fail(std::min<std::size_t>(csv.size(), 6) + 1,
                 "expected 5 or 6 fields (YOLO: class cx cy w h [conf]), got " +
                     std::to_string(csv.size()) +
                     (csv.size() > 6 ? " (a segmentation polygon? boxes are read)" : ""));
      const long long cls = whole_cell(csv, 0, "class");
      if (cls < 0) csv.fail(1, "expected a class 0 or more, got " + quoted(csv.cell(0)));
      ExternalBox b;
      b.frame = std::size_t(number - out.first_frame);
      for (auto [i, what, x] : {std::tuple{1, "cx", &b.u}, {2, "cy", &b.v}}) {
        *x = csv.number(i, what);
        if (!(*x >= 0 && *x <= 1))
          csv.fail(i + 1, std::string("expected a normalised ") + what + " in 0..1, got " +
                              quoted(csv.cell(i)));
      }
      b.w = positive_cell(csv, 3, "normalised w", 1.0);
      b.h = positive_cell(csv, 4, "normalised h", 1.0);
      b.score = csv.size() == 6 ? csv.number(5, "conf") : kNaN;
      b.source = out.files.size() - 1;
      b.line = csv.line();
      b.col = 2;
      ++out.rows;
      if (spec.class_id && cls != *spec.class_id) continue;
      out.boxes.push_back(b);
    }
  }
}

// Plain CSV: header frame,u,v[,w,h][,size][,score] in tsp's pixels.
void read_plain(const std::string& text, ExternalDetections& out) {
  CsvReader csv(text, out.name);
  const std::vector<std::string_view> header = csv.read_header("a header frame,u,v");
  enum Column { frame, u, v, w, h, size, score, confidence, skipped };
  std::map<std::string_view, Column> known = {
      {"frame", frame}, {"u", u},       {"v", v},
      {"w", w},         {"h", h},       {"size", size},
      {"score", score}, {"t", skipped}, {"confidence", confidence}};
  std::optional<std::size_t> field[skipped];  // each column's field, when present
  for (std::size_t i = 0; i < header.size(); ++i) {
    const auto k = known.find(header[i]);
    if (k == known.end())
      csv.fail(i + 1,
               "unknown column " + quoted(header[i]) + "; expected frame,u,v[,w,h][,size][,score]");
    if (k->second != skipped) {
      if (field[k->second]) csv.fail(i + 1, "column " + quoted(header[i]) + " twice");
      field[k->second] = i;
    }
  }
  for (const char* need : {"frame", "u", "v"})
    if (!field[known[need]])
      csv.fail(0, std::string("expected a column ") + need + " (header frame,u,v[,w,h][,score])");
  if (bool(field[w]) != bool(field[h])) csv.fail(0, "expected both of w,h (a box) or neither");
  if (field[w] && field[size]) csv.fail(*field[size] + 1, "expected w,h or size, not both");
  out.has_size = field[w] || field[size];
  std::size_t last = 0;
  bool any = false;
  while (csv.next()) {
    if (csv.size() != header.size())
      csv.fail(std::min(csv.size(), header.size()) + 1,
               "expected " + std::to_string(header.size()) + " fields as the header, got " +
                   std::to_string(csv.size()));
    const long long n = whole_cell(csv, *field[frame], "frame");
    if (n < 0)
      csv.fail(*field[frame] + 1,
               "expected a frame 0 or more, got " + quoted(csv.cell(*field[frame])));
    const std::size_t k = video_frame(csv, *field[frame], n, out.first_frame);
    if (any && k < last)
      csv.fail(*field[frame] + 1, "frame " + std::to_string(n) + " after frame " +
                                      std::to_string(last + out.first_frame) +
                                      ": expected frames in increasing order");
    last = k;
    any = true;
    if (csv.cell(*field[u]).empty() && csv.cell(*field[v]).empty()) continue;  // a gap row
    ++out.rows;
    ExternalBox b;
    b.frame = k;
    b.u = pixel_cell(csv, *field[u], "u");
    b.v = pixel_cell(csv, *field[v], "v");
    b.w = b.h = kNaN;
    if (field[w]) {
      b.w = positive_cell(csv, *field[w], "w", kMaxPixel);
      b.h = positive_cell(csv, *field[h], "h", kMaxPixel);
    } else if (field[size]) {
      b.w = b.h = positive_cell(csv, *field[size], "size", kMaxPixel);  // a disc of that diameter
    }
    b.score = field[score] ? csv.number_or_nan(*field[score], "score") : kNaN;
    // tsp's own detections.csv's confidence, kept so that it reads back the same.
    b.confidence = field[confidence] ? csv.number_or_nan(*field[confidence], "confidence") : kNaN;
    b.line = csv.line();
    b.col = *field[u] + 1;
    out.boxes.push_back(b);
  }
}

// One box a frame: the highest score of several; a tie (or none scored)
// is refused, naming both lines.
void choose(ExternalDetections& out, const std::string& hint) {
  std::stable_sort(out.boxes.begin(), out.boxes.end(),
                   [](const ExternalBox& a, const ExternalBox& b) { return a.frame < b.frame; });
  std::vector<ExternalBox> chosen;
  for (std::size_t i = 0; i < out.boxes.size();) {
    std::size_t j = i + 1;
    while (j < out.boxes.size() && out.boxes[j].frame == out.boxes[i].frame)
      ++j;
    std::size_t best = i;
    auto score = [&](std::size_t k) {
      return std::isnan(out.boxes[k].score) ? -std::numeric_limits<double>::infinity()
                                            : out.boxes[k].score;
    };
    for (std::size_t k = i + 1; k < j; ++k)
      if (score(k) > score(best)) best = k;
    for (std::size_t k = i; k < j; ++k)
      if (k != best && !(score(k) < score(best))) {
        const ExternalBox& a = out.boxes[std::min(k, best)];
        const ExternalBox& b = out.boxes[std::max(k, best)];
        throw InputError(out.files[b.source], b.line, 1,
                         "frame " + std::to_string(b.frame + out.first_frame) +
                             " has another box (" + out.where(a) +
                             ") and no higher confidence to choose one by; " + hint);
      }
    out.frames_with_several += j - i > 1;
    chosen.push_back(out.boxes[best]);
    i = j;
  }
  out.boxes = std::move(chosen);
}

}  // namespace

const char* format_name(ExternalFormat f) {
  switch (f) {
    case ExternalFormat::mot:
      return "mot";
    case ExternalFormat::yolo:
      return "yolo";
    case ExternalFormat::csv:
      return "csv";
  }
  return "?";
}

ExternalSpec check_external_options(const ExternalDetectionOptions& o) {
  ExternalSpec s;
  s.file = o.file;
  if (o.file.empty()) {
    for (const auto& [name, value] : {std::pair{"detections-format", &o.format},
                                      {"detections-id", &o.id},
                                      {"detections-class", &o.class_id},
                                      {"detections-first-frame", &o.first_frame},
                                      {"detections-origin", &o.origin},
                                      {"frame-size", &o.frame_size}})
      if (!value->empty())
        throw ConfigError(std::string(name) +
                          ": for --detections FILE (detections from another "
                          "detector)");
    return s;
  }
  if (o.format == "mot")
    s.format = ExternalFormat::mot;
  else if (o.format == "yolo")
    s.format = ExternalFormat::yolo;
  else if (o.format == "csv")
    s.format = ExternalFormat::csv;
  else if (!o.format.empty())
    throw ConfigError("detections-format: expected mot, yolo or csv, got '" + o.format + "'");
  if (!o.id.empty())
    s.id = whole_option("detections-id", o.id, std::numeric_limits<long long>::min());
  if (!o.class_id.empty()) s.class_id = whole_option("detections-class", o.class_id, 0);
  if (!o.first_frame.empty())
    s.first_frame = whole_option("detections-first-frame", o.first_frame, 0);
  if (!o.origin.empty()) {
    const long long origin = whole_option("detections-origin", o.origin, 0);
    if (origin > 1) throw ConfigError("detections-origin: expected 0 or 1, got '" + o.origin + "'");
    s.origin = int(origin);
  }
  if (!o.frame_size.empty()) s.frame_size = frame_size_option(o.frame_size);
  if (s.id && s.format && *s.format != ExternalFormat::mot)
    throw ConfigError("detections-id: picks a track of a MOT file, not of --detections-format " +
                      o.format);
  if (s.class_id && s.format && *s.format != ExternalFormat::yolo)
    throw ConfigError(
        "detections-class: picks a class of YOLO labels, not of "
        "--detections-format " +
        o.format);
  return s;
}

std::string ExternalDetections::where(const ExternalBox& b) const {
  return (b.source < files.size() ? files[b.source] : name) + ":" + std::to_string(b.line);
}

std::optional<Detection> ExternalDetections::at(std::size_t k, cv::Size size) const {
  const auto it = std::lower_bound(boxes.begin(), boxes.end(), k,
                                   [](const ExternalBox& b, std::size_t f) { return b.frame < f; });
  if (it == boxes.end() || it->frame != k) return std::nullopt;
  const ExternalBox& b = *it;
  const std::string& file = b.source < files.size() ? files[b.source] : name;
  double u = b.u, v = b.v, w = b.w, h = b.h;
  if (normalised) {
    if (size.empty())
      throw InputError(file, b.line, b.col,
                       "YOLO's normalised boxes need the frame size: give the video or "
                       "--frame-size WxH");
    // 0..1 edge to edge: the left edge of the frame is -0.5 in pixels.
    u = b.u * size.width - 0.5;
    v = b.v * size.height - 0.5;
    w = b.w * size.width;
    h = b.h * size.height;
  }
  if (!size.empty() && !(u >= -0.5 && u <= size.width - 0.5 && v >= -0.5 && v <= size.height - 0.5))
    throw InputError(file, b.line, b.col,
                     "the centre " + number_text(u) + "," + number_text(v) +
                         " px lies outside the " + std::to_string(size.width) + "x" +
                         std::to_string(size.height) + " frame");
  Detection d;
  d.u = u;
  d.v = v;
  d.score = b.score;
  d.confidence = b.confidence;
  if (has_size) {
    d.size = box_diameter(w, h);
    d.area = int(std::lround(std::min(w * h, 1e9)));
    const int x0 = int(std::lround(u - w / 2 + 0.5)), x1 = int(std::lround(u + w / 2 - 0.5));
    const int y0 = int(std::lround(v - h / 2 + 0.5)), y1 = int(std::lround(v + h / 2 - 0.5));
    d.box = cv::Rect(x0, y0, std::max(1, x1 - x0 + 1), std::max(1, y1 - y0 + 1));
    // The box takes in a pixel of the frame's edge: part of the target may
    // be outside, so its size may be short (as the detectors' clipped).
    d.clipped = !size.empty() && (u - w / 2 < 0 || v - h / 2 < 0 || u + w / 2 > size.width - 1 ||
                                  v + h / 2 > size.height - 1);
  } else {
    d.size = kNaN;  // a point: no size to place by
    d.box = cv::Rect(int(std::lround(u)), int(std::lround(v)), 1, 1);
  }
  return d;
}

ExternalDetections read_external_detections(const ExternalSpec& spec) {
  ExternalDetections out;
  out.name = spec.file.string();
  const bool folder = fs::is_directory(spec.file);
  std::string text;
  std::optional<ExternalFormat> format = spec.format;
  if (folder) {
    if (format && *format != ExternalFormat::yolo)
      throw InputError(out.name, 0, 0,
                       std::string("is a folder; expected a ") + format_name(*format) + " file");
    format = ExternalFormat::yolo;
  } else {
    text = read_input_text(spec.file);
    if (format == ExternalFormat::yolo)
      throw InputError(out.name, 0, 0,
                       "expected a folder of YOLO label files (NAME_<frame>.txt, one a frame)");
    if (!format) {
      // A MOT row starts with its frame number, a plain CSV with its header.
      CsvReader csv(text, out.name);
      if (!csv.next())
        throw InputError(out.name, 0, 0, "empty; expected MOT rows or a header frame,u,v");
      double x = 0;
      if (parse_number(csv.cell(0), x) == NumberParse::Ok)
        format = ExternalFormat::mot;
      else if (csv.cell(0) == "frame")
        format = ExternalFormat::csv;
      else
        csv.fail(1,
                 "expected a MOT row (frame,id,bb_left,...) or a header frame,u,v; or give "
                 "--detections-format");
    }
  }
  out.format = *format;
  if (spec.id && out.format != ExternalFormat::mot)
    throw ConfigError(std::string("detections-id: picks a track of a MOT file; ") + out.name +
                      " is " + format_name(out.format));
  if (spec.class_id && out.format != ExternalFormat::yolo)
    throw ConfigError(std::string("detections-class: picks a class of YOLO labels; ") + out.name +
                      " is " + format_name(out.format));
  out.first_frame = spec.first_frame.value_or(out.format == ExternalFormat::csv ? 0 : 1);
  out.origin = spec.origin.value_or(1);
  std::string hint;
  switch (out.format) {
    case ExternalFormat::mot:
      out.files = {out.name};
      out.has_size = true;
      read_mot(text, spec, out);
      out.choice = spec.id ? "track id " + std::to_string(*spec.id)
                           : "the highest confidence box of each frame";
      hint = spec.id ? "one box a frame of a track expected" : "give --detections-id";
      break;
    case ExternalFormat::yolo:
      out.normalised = out.has_size = true;
      read_yolo(spec, out);
      out.choice = spec.class_id ? "the highest confidence box of class " +
                                       std::to_string(*spec.class_id) + " in each frame"
                                 : "the highest confidence box of each frame";
      hint = "give --detections-class, or labels with a conf column";
      break;
    case ExternalFormat::csv:
      out.files = {out.name};
      read_plain(text, out);
      out.choice = "one row a frame (the highest score of several)";
      hint = "a score column chooses the highest";
      break;
  }
  if (out.boxes.empty())
    throw InputError(out.name, 0, 0,
                     out.rows
                         ? "no box of the chosen " + std::string(spec.id ? "track id" : "class") +
                               " (" + std::to_string(out.rows) + " read)"
                         : std::string("no detections"));
  choose(out, hint);
  return out;
}

}  // namespace tsp::vision
