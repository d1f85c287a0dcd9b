// Detections from another detector: files the test writes with boxes of
// known place, read back as tsp's pixel centres worked out here by hand
// (the half-pixel conventions of MOT, YOLO and tsp's own), the choice of
// one box a frame, and every malformed file refused at its line and field.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "../support/tool_runner.hpp"
#include "core/error.hpp"
#include "vision/external_detections.hpp"

namespace fs = std::filesystem;
using namespace tsp::vision;
using tsp::testing::spit;

namespace {

class External : public ::testing::Test {
 protected:
  // The detections of `text` written to `name` (a folder for YOLO: files).
  ExternalDetections read(const std::string& name, const std::string& text,
                          ExternalDetectionOptions o = {}) {
    spit(dir_ / name, text);
    o.file = (dir_ / name).string();
    return read_external_detections(check_external_options(o));
  }
  fs::path yolo(const std::vector<std::pair<std::string, std::string>>& files) {
    const fs::path folder = dir_ / "labels";
    fs::create_directories(folder);
    for (const auto& [name, text] : files)
      spit(folder / name, text);
    return folder;
  }
  ExternalDetections read_yolo(const fs::path& folder, ExternalDetectionOptions o = {}) {
    o.file = folder.string();
    return read_external_detections(check_external_options(o));
  }
  // The one-line message reading `text` as `name` fails with.
  std::string error(const std::string& name, const std::string& text,
                    ExternalDetectionOptions o = {}) {
    try {
      read(name, text, std::move(o));
    } catch (const std::exception& e) {
      return e.what();
    }
    return "no error";
  }
  tsp::testing::Scratch scratch_{"external-detections-test"};
  const fs::path& dir_ = scratch_.work();
};

}  // namespace

TEST_F(External, MotBoxCentresWithTheOneBasedPixelsOfTheDevkit) {
  // 1-based frames and pixels: bb_left 1 is the frame's first column, so a
  // box of width w from bb_left covers columns bb_left-1 .. bb_left+w-2 of
  // tsp's (0-based), and its middle is bb_left + w/2 - 1.5.
  const ExternalDetections d = read("det.txt",
                                    "1,7,101,51,10,20,0.9,-1,-1,-1\n"
                                    "3,7,1,1,1,1,-1,-1,-1,-1\n"       // the top-left pixel
                                    "4,7,1,1,640,480,0.5,-1,-1,-1\n"  // the whole frame
                                    "2,7,200.5,100.25,3,5,1,-1,-1,-1\n");
  EXPECT_EQ(d.format, ExternalFormat::mot);
  EXPECT_EQ(d.rows, 4u);
  EXPECT_EQ(d.frame_count(), 4u);
  const cv::Size frame(640, 480);
  const auto a = d.at(0, frame);
  ASSERT_TRUE(a);
  EXPECT_DOUBLE_EQ(a->u, 104.5);  // 101 + 5 - 1.5
  EXPECT_DOUBLE_EQ(a->v, 59.5);   // 51 + 10 - 1.5
  EXPECT_DOUBLE_EQ(a->size, std::sqrt(200.0));
  EXPECT_DOUBLE_EQ(a->score, 0.9);
  EXPECT_FALSE(a->clipped);
  EXPECT_EQ(a->box, cv::Rect(100, 50, 10, 20));  // the 0-based pixels it covers
  // Rows in any order (MOT ground truth comes sorted by id).
  const auto b = d.at(1, frame);
  ASSERT_TRUE(b);
  EXPECT_DOUBLE_EQ(b->u, 200.5);   // 200.5 + 1.5 - 1.5
  EXPECT_DOUBLE_EQ(b->v, 101.25);  // 100.25 + 2.5 - 1.5
  const auto corner = d.at(2, frame);
  ASSERT_TRUE(corner);
  EXPECT_DOUBLE_EQ(corner->u, 0.0);
  EXPECT_DOUBLE_EQ(corner->v, 0.0);
  EXPECT_TRUE(std::isnan(corner->score));  // conf -1: none given
  EXPECT_TRUE(corner->clipped);            // it takes in the frame's edge pixels
  const auto whole = d.at(3, frame);
  ASSERT_TRUE(whole);
  EXPECT_DOUBLE_EQ(whole->u, 319.5);
  EXPECT_DOUBLE_EQ(whole->v, 239.5);
  EXPECT_TRUE(whole->clipped);
  EXPECT_FALSE(d.at(4, frame));
}

TEST_F(External, MotWithZeroBasedPixelsAndFrames) {
  // The same box as 101,51 of the devkit's, numbered from 0 (OpenCV's Rect).
  ExternalDetectionOptions o;
  o.origin = "0";
  o.first_frame = "0";
  const ExternalDetections d = read("det.txt", "0,1,100,50,10,20,1\n", o);
  const auto a = d.at(0, {640, 480});
  ASSERT_TRUE(a);
  EXPECT_DOUBLE_EQ(a->u, 104.5);  // 100 + 5 - 0.5
  EXPECT_DOUBLE_EQ(a->v, 59.5);
}

TEST_F(External, MotChoosesTheHighestConfidenceOrTheTrackAsked) {
  const std::string text =
      "1,1,10,10,4,4,0.3\n"
      "1,2,50,50,4,4,0.8\n"
      "2,1,12,10,4,4,0.9\n"
      "2,2,52,50,4,4,0.2\n";
  const ExternalDetections best = read("det.txt", text);
  EXPECT_EQ(best.frames_with_several, 2u);
  EXPECT_DOUBLE_EQ(best.at(0, {})->u, 50 + 2 - 1.5);  // id 2 (0.8)
  EXPECT_DOUBLE_EQ(best.at(1, {})->u, 12 + 2 - 1.5);  // id 1 (0.9)
  ExternalDetectionOptions o;
  o.id = "2";
  const ExternalDetections two = read("det.txt", text, o);
  EXPECT_EQ(two.frames_with_several, 0u);
  EXPECT_DOUBLE_EQ(two.at(0, {})->u, 50 + 2 - 1.5);
  EXPECT_DOUBLE_EQ(two.at(1, {})->u, 52 + 2 - 1.5);
  EXPECT_EQ(two.choice, "track id 2");
  o.id = "3";
  EXPECT_NE(error("det.txt", text, o).find("det.txt: no box of the chosen track id (4 read)"),
            std::string::npos);
  // Nothing to choose by: refused at the second box's line.
  const std::string tie = error("tie.txt", "1,1,10,10,4,4,-1\n1,2,50,50,4,4,-1\n");
  EXPECT_NE(tie.find("tie.txt:2:1: frame 1 has another box ("), std::string::npos) << tie;
  EXPECT_NE(tie.find("tie.txt:1) and no higher confidence"), std::string::npos) << tie;
  EXPECT_NE(tie.find("give --detections-id"), std::string::npos) << tie;
  EXPECT_NE(error("tie.txt", "1,1,10,10,4,4,0.5\n1,2,50,50,4,4,0.5\n").find("tie.txt:2:1:"),
            std::string::npos);
}

TEST_F(External, YoloNormalisedBoxesInPixels) {
  // 0..1 edge to edge: cx 0.5 of 640 columns is the line between columns
  // 319 and 320, 319.5 in tsp's pixels; a width 0.1 is 64 px.
  const fs::path folder = yolo({{"clip_1.txt", "0 0.5 0.25 0.1 0.2 0.8\n1 0.1 0.1 0.05 0.05 0.9\n"},
                                {"clip_3.txt", ""},
                                {"clip_4.txt", "0 0.025 0.5 0.05 0.1\n"},
                                {"clip_1.jpg", "not a label"}});
  ExternalDetectionOptions o;
  o.class_id = "0";
  const ExternalDetections d = read_yolo(folder, o);
  EXPECT_EQ(d.format, ExternalFormat::yolo);
  EXPECT_EQ(d.rows, 3u);
  EXPECT_EQ(d.frame_count(), 4u);  // file 4 is frame 3 (1-based, as a YOLO video run)
  const cv::Size frame(640, 480);
  const auto a = d.at(0, frame);
  ASSERT_TRUE(a);
  EXPECT_DOUBLE_EQ(a->u, 319.5);
  EXPECT_DOUBLE_EQ(a->v, 119.5);  // 0.25 * 480 - 0.5
  EXPECT_DOUBLE_EQ(a->size, std::sqrt(64.0 * 96.0));
  EXPECT_DOUBLE_EQ(a->score, 0.8);
  EXPECT_FALSE(d.at(1, frame));  // no file
  EXPECT_FALSE(d.at(2, frame));  // an empty file
  const auto edge = d.at(3, frame);
  ASSERT_TRUE(edge);
  EXPECT_DOUBLE_EQ(edge->u, 15.5);  // 0.025 * 640 - 0.5, its box 32 px from the left edge
  EXPECT_TRUE(edge->clipped);
  EXPECT_TRUE(std::isnan(edge->score));  // no conf column
  // Without the class: the highest conf (class 1's).
  const ExternalDetections any = read_yolo(folder);
  EXPECT_DOUBLE_EQ(any.at(0, frame)->u, 63.5);  // 0.1 * 640 - 0.5
  EXPECT_DOUBLE_EQ(any.at(0, frame)->size, std::sqrt(32.0 * 24.0));
  // The frame size is needed.
  try {
    d.at(0, {});
    ADD_FAILURE() << "no error";
  } catch (const tsp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("clip_1.txt:1:2: YOLO's normalised boxes need the frame"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(External, YoloFilesNamedByTheFrameAlone) {
  const fs::path folder = yolo({{"000002.txt", "0 0.5 0.5 0.1 0.1\n"}});
  const ExternalDetections d = read_yolo(folder);
  EXPECT_FALSE(d.at(0, {100, 100}));
  EXPECT_DOUBLE_EQ(d.at(1, {100, 100})->u, 49.5);
}

TEST_F(External, PlainCsvInTspsOwnPixels) {
  const ExternalDetections points = read("p.csv", "frame,u,v\n0,10.25,20.5\n2,30,40\n");
  EXPECT_EQ(points.format, ExternalFormat::csv);
  EXPECT_FALSE(points.has_size);
  const auto a = points.at(0, {640, 480});
  ASSERT_TRUE(a);
  EXPECT_DOUBLE_EQ(a->u, 10.25);
  EXPECT_DOUBLE_EQ(a->v, 20.5);
  EXPECT_TRUE(std::isnan(a->size));  // a point: no size
  EXPECT_FALSE(a->clipped);
  EXPECT_FALSE(points.at(1, {640, 480}));
  // A box: the disc of its inscribed ellipse's area, sqrt(w h).
  const ExternalDetections boxes =
      read("b.csv", "frame,u,v,w,h,score\n0,100,50,8,2,0.7\n0,200,50,8,8,0.9\n");
  EXPECT_TRUE(boxes.has_size);
  EXPECT_DOUBLE_EQ(boxes.at(0, {})->u, 200);  // the higher score of two
  EXPECT_DOUBLE_EQ(boxes.at(0, {})->size, 8.0);
  const ExternalDetections b2 = read("b2.csv", "frame,u,v,w,h\n0,100,50,8,2\n");
  EXPECT_DOUBLE_EQ(b2.at(0, {})->size, 4.0);
  // tsp's own detections.csv reads back: t skipped, gap rows gaps, size a diameter.
  const ExternalDetections own = read("detections.csv",
                                      "frame,t,u,v,size,score\n"
                                      "0,0.000000,12.500,7.250,3.000,9.50\n"
                                      "1,0.040000,,,,\n"
                                      "2,0.080000,13.000,7.500,3.500,8.00\n");
  EXPECT_EQ(own.rows, 2u);
  EXPECT_DOUBLE_EQ(own.at(0, {})->u, 12.5);
  EXPECT_DOUBLE_EQ(own.at(0, {})->size, 3.0);
  EXPECT_DOUBLE_EQ(own.at(0, {})->score, 9.5);
  EXPECT_FALSE(own.at(1, {}));
  EXPECT_DOUBLE_EQ(own.at(2, {})->size, 3.5);
  EXPECT_TRUE(std::isnan(own.at(0, {})->confidence));  // the older form has none
  // The newer form, with confidence last: read into the detection.
  const ExternalDetections newer = read("detections.csv",
                                        "frame,t,u,v,size,score,confidence\n"
                                        "0,0.000000,12.500,7.250,3.000,9.50,0.625\n"
                                        "1,0.040000,,,,,\n");
  EXPECT_EQ(newer.rows, 1u);
  EXPECT_DOUBLE_EQ(newer.at(0, {})->u, 12.5);
  EXPECT_DOUBLE_EQ(newer.at(0, {})->confidence, 0.625);
  EXPECT_FALSE(newer.at(1, {}));
}

TEST_F(External, ACentreOutsideTheFrameIsRefusedAtItsLine) {
  const ExternalDetections d = read("p.csv", "frame,u,v\n0,10,20\n1,700,20\n");
  EXPECT_TRUE(d.at(0, {640, 480}));
  try {
    d.at(1, {640, 480});
    ADD_FAILURE() << "no error";
  } catch (const tsp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.csv:3:2: the centre 700,20 px lies outside the "
                                         "640x480 frame"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(External, MalformedFilesFailAtTheirLineAndField) {
  struct Case {
    std::string name, text, message;
  };
  const std::string mot = "1,1,10,10,5,5,1\n";
  const std::vector<Case> cases = {
      {"a.txt", "", "a.txt: empty; expected MOT rows or a header frame,u,v"},
      {"a.txt", "hello,world\n", "a.txt:1:1: expected a MOT row"},
      {"a.txt", "1,1,10,10,5\n", "a.txt:1:6: expected bb_height (MOT: frame,id,"},
      {"a.txt", mot + "1,1,abc,10,5,5,1\n", "a.txt:2:3: expected a number for bb_left, got 'abc'"},
      {"a.txt", "0,1,10,10,5,5,1\n", "a.txt:1:1: frame 0 is before the first frame, 1"},
      {"a.txt", "-3,1,10,10,5,5,1\n", "a.txt:1:1: frame -3 is before the first frame"},
      {"a.txt", "1.5,1,10,10,5,5,1\n", "a.txt:1:1: expected a whole number for frame, got '1.5'"},
      {"a.txt", "1,1,10,10,0,5,1\n", "a.txt:1:5: expected a positive bb_width"},
      {"a.txt", "1,1,10,10,5,5,nan\n", "a.txt:1:7: expected a number for conf, got 'nan'"},
      {"a.txt", "1,1,1e300,10,5,5,1\n", "a.txt:1:3: expected a pixel coordinate for bb_left"},
      {"a.txt", "99999999999,1,10,10,5,5,1\n", "a.txt:1:1: frame 99999999999 is beyond the"},
      {"a.txt", "1,x,10,10,5,5,1\n", "a.txt:1:2: expected a number for id"},
      {"b.csv", "frame,u\n0,1\n", "b.csv:1: expected a column v"},
      {"b.csv", "frame,u,v,w\n", "b.csv:1: expected both of w,h (a box) or neither"},
      {"b.csv", "frame,u,v,x\n", "b.csv:1:4: unknown column 'x'"},
      {"b.csv", "frame,u,v,u\n", "b.csv:1:4: column 'u' twice"},
      {"b.csv", "frame,u,v,w,h,size\n", "b.csv:1:6: expected w,h or size, not both"},
      {"b.csv", "frame,u,v\n0,1\n", "b.csv:2:3: expected 3 fields as the header, got 2"},
      {"b.csv", "frame,u,v\n0,1,2,3\n", "b.csv:2:4: expected 3 fields as the header, got 4"},
      {"b.csv", "frame,u,v\n-1,1,2\n", "b.csv:2:1: expected a frame 0 or more, got '-1'"},
      {"b.csv", "frame,u,v\n1,1,2\n0,1,2\n", "b.csv:3:1: frame 0 after frame 1"},
      {"b.csv", "frame,u,v\n0,1,2\n0,3,4\n", "b.csv:3:1: frame 0 has another box ("},
      {"b.csv", "frame,u,v\n0,x,2\n", "b.csv:2:2: expected a number for u, got 'x'"},
      {"b.csv", "frame,u,v\n0,,2\n", "b.csv:2:2: expected a number for u, got ''"},
      {"b.csv", "frame,u,v,w,h\n0,1,2,-1,3\n", "b.csv:2:4: expected a positive w"},
      {"b.csv", "frame,u,v,w,h\n0,1,2,3,\n", "b.csv:2:5: expected a number for h"},
      {"b.csv", "frame,u,v\n", "b.csv: no detections"},
      {"b.csv", "frame,u,v\n0,,\n", "b.csv: no detections"},
  };
  for (const Case& c : cases) {
    const std::string e = error(c.name, c.text);
    EXPECT_NE(e.find((dir_ / c.message).string()), std::string::npos)
        << c.text << "\n  gave: " << e;
  }
}

TEST_F(External, MalformedYoloLabelsFailAtTheirFileLineAndField) {
  struct Case {
    std::vector<std::pair<std::string, std::string>> files;
    std::string message;  // after the folder
  };
  const std::vector<Case> cases = {
      {{{"c_1.txt", "0 0.5 0.5 0.1\n"}}, "c_1.txt:1:5: expected 5 or 6 fields (YOLO"},
      {{{"c_1.txt", "0 1.5 0.5 0.1 0.1\n"}}, "c_1.txt:1:2: expected a normalised cx in 0..1"},
      {{{"c_1.txt", "0 0.5 0.5 0.1 1.2\n"}}, "c_1.txt:1:5: expected a positive normalised h"},
      {{{"c_1.txt", "-1 0.5 0.5 0.1 0.1\n"}}, "c_1.txt:1:1: expected a class 0 or more"},
      {{{"c_1.txt", "0 0.5 0.5 0.1 0.1\n"}, {"c_2.txt", "a 0.5 0.5 0.1 0.1\n"}},
       "c_2.txt:1:1: expected a number for class"},
      {{{"notes.txt", ""}}, "notes.txt: expected a YOLO label file named NAME_<frame>.txt"},
      {{{"a_1.txt", ""}, {"b_2.txt", ""}}, "_2.txt: another video's labels"},
      {{{"1.txt", ""}, {"01.txt", ""}}, "1.txt: frame 1 again"},
      {{{"c_0.txt", ""}}, "c_0.txt: frame 0 is before the first frame, 1"},
      {{{"c_1.txt", "0 0.5 0.5 0.1 0.1\n0 0.2 0.5 0.1 0.1\n"}},
       "c_1.txt:2:1: frame 1 has another box"},
      {{{"c_1.jpg", ""}}, "labels: no YOLO label files"},
  };
  for (const Case& c : cases) {
    fs::remove_all(dir_ / "labels");
    const fs::path folder = yolo(c.files);
    std::string e = "no error";
    try {
      read_yolo(folder);
    } catch (const std::exception& x) {
      e = x.what();
    }
    EXPECT_NE(e.find(c.message), std::string::npos) << c.message << "\n  gave: " << e;
  }
  // A format that is not the content's.
  fs::remove_all(dir_ / "labels");
  ExternalDetectionOptions o;
  o.format = "mot";
  const fs::path folder = yolo({{"c_1.txt", ""}});
  try {
    read_yolo(folder, o);
    ADD_FAILURE() << "no error";
  } catch (const tsp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("labels: is a folder; expected a mot file"),
              std::string::npos)
        << e.what();
  }
  o.format = "yolo";
  EXPECT_NE(error("a.txt", "1,1,10,10,5,5,1\n", o).find("expected a folder of YOLO label files"),
            std::string::npos);
}

TEST_F(External, OptionsCheckedNamingTheOption) {
  struct Case {
    ExternalDetectionOptions o;
    std::string message;
  };
  auto with = [](auto set) {
    ExternalDetectionOptions o;
    o.file = "det.txt";
    set(o);
    return o;
  };
  const std::vector<Case> cases = {
      {with([](auto& o) { o.format = "xml"; }), "detections-format: expected mot, yolo or csv"},
      {with([](auto& o) { o.id = "1.5"; }), "detections-id: expected a whole number, got '1.5'"},
      {with([](auto& o) { o.id = "one"; }), "detections-id"},
      {with([](auto& o) { o.class_id = "-1"; }), "detections-class: must be 0 or more"},
      {with([](auto& o) { o.origin = "2"; }), "detections-origin: expected 0 or 1"},
      {with([](auto& o) { o.first_frame = "-1"; }), "detections-first-frame: must be 0 or more"},
      {with([](auto& o) { o.frame_size = "640"; }), "frame-size: expected WxH"},
      {with([](auto& o) { o.frame_size = "640x0"; }), "frame-size: expected WxH"},
      {with([](auto& o) { o.frame_size = "640x48.5"; }), "frame-size: expected WxH"},
      {with([](auto& o) {
         o.format = "csv";
         o.id = "1";
       }),
       "detections-id: picks a track of a MOT file"},
      {with([](auto& o) {
         o.format = "mot";
         o.class_id = "1";
       }),
       "detections-class: picks a class of YOLO labels"},
      {[] {
         ExternalDetectionOptions o;
         o.id = "3";
         return o;
       }(),
       "detections-id: for --detections FILE"},
  };
  for (const Case& c : cases) {
    std::string e = "no error";
    try {
      check_external_options(c.o);
    } catch (const tsp::ConfigError& x) {
      e = x.what();
    }
    EXPECT_NE(e.find(c.message), std::string::npos) << c.message << "\n  gave: " << e;
  }
  EXPECT_EQ(check_external_options(with([](auto& o) { o.frame_size = "320x240"; })).frame_size,
            cv::Size(320, 240));
  // An id on a file that turns out not to be MOT.
  ExternalDetectionOptions o;
  o.id = "1";
  EXPECT_NE(error("p.csv", "frame,u,v\n0,1,2\n", o).find("detections-id: picks a track of a MOT"),
            std::string::npos);
}
