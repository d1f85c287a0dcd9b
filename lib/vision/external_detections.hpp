#pragma once
// Detections from another detector (a YOLO run, a MOT tracker), read from a
// file in place of running one: tsp-ingest --detections FILE.
//
//   ExternalDetectionOptions o;
//   o.file = "det.txt";                                   // MOT, YOLO folder or plain CSV
//   const ExternalDetections d = read_external_detections(check_external_options(o));
//   for (std::size_t k = 0; k < frames; ++k)
//     if (auto det = d.at(k, {640, 480})) use(det->u, det->v);   // else: a gap
//
// Three formats, told apart by the content (a folder is YOLO):
// - MOT challenge CSV: frame,id,bb_left,bb_top,bb_width,bb_height,conf[,...]
//   with 1-based frames and the box's top-left corner in 1-based pixels
//   (the MOT devkit's: the top-left pixel is 1,1), in any row order;
// - YOLO: a folder of NAME_<frame>.txt (or <frame>.txt), 1-based frames as
//   a YOLO video run numbers them, lines "class cx cy w h [conf]"
//   normalised to the frame's width and height (0..1, edge to edge);
// - plain CSV: header frame,u,v[,w,h][,size][,score], frame 0-based and u,v
//   in tsp's own pixels (the centre of the top-left pixel at 0,0, as
//   detections.csv), frames in increasing order (tsp's detections.csv reads
//   back: its t column is skipped, a row with empty u,v is a gap).
// One box a frame is used: with several, the one of --detections-id (MOT)
// or --detections-class (YOLO), then the highest confidence; a tie with
// nothing to tell them apart is refused. The common mistake is a 0-based
// MOT file from a tracker of one's own: give --detections-origin 0 (and
// --detections-first-frame 0), else the centres are one pixel off.

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "vision/detection.hpp"

namespace tsp::vision {

/// The settings as tsp-ingest takes them (flags --detections...); the
/// strings empty when not given.
struct ExternalDetectionOptions {
  std::string file;         ///< the detections; empty: run a detector
  std::string format;       ///< mot, yolo, csv; empty: from the content
  std::string id;           ///< MOT: only this track id
  std::string class_id;     ///< YOLO: only this class
  std::string first_frame;  ///< the file's number of the video's first frame (MOT, YOLO 1; CSV 0)
  std::string origin;       ///< MOT: the number of the top-left pixel (1, or 0)
  std::string frame_size;   ///< "WxH": the frame without a video (YOLO needs it)
};

enum class ExternalFormat { mot, yolo, csv };
const char* format_name(ExternalFormat f);

/// The settings checked.
struct ExternalSpec {
  std::filesystem::path file;
  std::optional<ExternalFormat> format;  ///< nothing: from the content
  std::optional<long long> id, class_id;
  std::optional<long long> first_frame;  ///< nothing: the format's own
  std::optional<int> origin;             ///< nothing: 1
  cv::Size frame_size;                   ///< empty: not given
};

/// Checks `o`; throws ConfigError naming the option.
ExternalSpec check_external_options(const ExternalDetectionOptions& o);

/// One box (or point) as the file gives it.
struct ExternalBox {
  std::size_t frame = 0;  ///< 0-based: the video's frame
  /// Centre in tsp's pixels, or, normalised (YOLO), in 0..1 of the frame
  /// edge to edge; w, h NaN for a point.
  double u = 0.0, v = 0.0, w = 0.0, h = 0.0;
  double score = 0.0;  ///< the file's confidence; NaN when it has none
  /// A tsp detections.csv's confidence column (0..1); NaN when absent.
  double confidence = std::numeric_limits<double>::quiet_NaN();
  std::size_t source = 0, line = 0;  ///< the file (index into `files`) and line
  std::size_t col = 0;               ///< the field of its centre (for messages)
};

/// The boxes of a file, one a frame, and how they were chosen.
struct ExternalDetections {
  ExternalFormat format = ExternalFormat::csv;
  std::string name;                     ///< the file or folder, for messages
  std::vector<std::string> files;       ///< where each box came from (YOLO: a file a frame)
  std::vector<ExternalBox> boxes;       ///< the chosen box of each frame with one, by frame
  bool normalised = false;              ///< YOLO: u, v, w, h in 0..1 of the frame
  bool has_size = false;                ///< boxes (w,h or size), not points
  std::size_t rows = 0;                 ///< boxes read (before choosing)
  std::size_t frames_with_several = 0;  ///< frames where one of several was chosen
  std::string choice;                   ///< how a frame's box is chosen, in words
  long long first_frame = 0;            ///< the file's number of frame 0
  int origin = 0;                       ///< MOT: the number of the top-left pixel

  /// Frames up to the last with a box (0 without any).
  std::size_t frame_count() const { return boxes.empty() ? 0 : boxes.back().frame + 1; }
  /// The detection of frame `k` in a frame of `size` (empty: unknown; then
  /// nothing is clipped). Throws InputError at the box's line when YOLO's
  /// has no size, or its centre lies outside the frame.
  std::optional<Detection> at(std::size_t k, cv::Size size) const;
  /// "file:line" of a box, for messages.
  std::string where(const ExternalBox& b) const;
};

/// Reads the file (a folder for YOLO). Throws InputError "file:line:col:
/// what was expected" for a malformed row, a negative or out-of-order
/// frame (plain CSV), a frame twice with nothing to choose by, or no box.
ExternalDetections read_external_detections(const ExternalSpec& spec);

/// A box's diameter as Detection::size has it: the disc of the area of the
/// ellipse inscribed in the box, sqrt(w h) (a round target's own diameter).
inline double box_diameter(double w, double h) {
  return std::sqrt(w * h);
}

}  // namespace tsp::vision
