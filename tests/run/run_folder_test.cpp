// The run folder read back: track.csv and predictions.csv from their
// writers, and the errors of files that are not a run's.
#include "run/run_folder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "run/run_table.hpp"
#include "run/run_writer.hpp"

namespace tsp {
namespace {

namespace fs = std::filesystem;

TrackPoint<double> point(double t, TrackStatus status, ResetCause reset = ResetCause::None) {
  TrackPoint<double> p;
  p.t = t;
  p.status = status;
  p.reset = reset;
  p.belief.x = Vec2(1.25 + t, -3.5);
  p.belief.P << 0.1 / 3, 0.001, 0.001, 0.2;
  p.innovation = Vec2(0.5, -0.25);
  p.nis = 1.5;
  return p;
}

/// What `read` throws as an InputError, or "" when it reads.
template <typename Read>
std::string error(Read&& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RunFolder, TrackRowsReadBackAsWritten) {
  std::string text;
  RunCsvWriter files([&](std::string_view t) { text += t; }, [](std::string_view) {});
  files.track(point(0.0, TrackStatus::Reset, ResetCause::FirstFix));
  files.track(point(0.05, TrackStatus::Updated));
  TrackPoint<double> gated = point(0.075, TrackStatus::Gated);
  gated.gate_ratio = 2.5;
  gated.gate = GateKind::Nis;
  files.track(gated);
  TrackPoint<double> lost = point(0.1, TrackStatus::Lost);
  lost.belief.x.setConstant(std::nan(""));
  files.track(lost);
  files.finish();
  const std::vector<TrackRow> rows = parse_track_csv(text, "track.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].status, TrackStatus::Reset);
  EXPECT_EQ(rows[0].reset, ResetCause::FirstFix);
  EXPECT_EQ(rows[1].t, 0.05);
  EXPECT_EQ(rows[1].x, Vec2(1.3, -3.5));  // 6 decimals, exact here
  EXPECT_EQ(rows[1].P(0, 0), 0.1 / 3);    // the covariance exactly
  EXPECT_EQ(rows[1].P(0, 1), 0.001);
  EXPECT_EQ(rows[1].P(1, 0), 0.001);
  EXPECT_EQ(rows[1].innovation, Vec2(0.5, -0.25));
  EXPECT_EQ(rows[1].nis, 1.5);
  EXPECT_TRUE(std::isnan(rows[1].gate_ratio));
  EXPECT_EQ(rows[1].gate, GateKind::None);
  EXPECT_EQ(rows[2].status, TrackStatus::Gated);
  EXPECT_EQ(rows[2].gate_ratio, 2.5);
  EXPECT_EQ(rows[2].gate, GateKind::Nis);
  EXPECT_NE(text.find(",2.500000,nis,"), std::string::npos) << text;
  EXPECT_TRUE(rows[1].has_estimate());
  EXPECT_FALSE(rows[3].has_estimate());
  EXPECT_TRUE(std::isnan(rows[3].P(0, 0)));
}

// A track.csv from before the gate columns reads as it did: no ratio, no gate.
TEST(RunFolder, TrackFilesFromBeforeTheGateColumnsRead) {
  const std::string old =
      "t,pe,pn,p_ee,p_en,p_nn,status,reset,innov_e,innov_n,nis,model,speed,heading_e,heading_n,"
      "turn_rate,centre_e,centre_n,radius\n"
      "0.5,1,2,0.1,0,0.1,gated,,3,4,250,circle,4.5,1,0,0.2,1,22,20\n";
  const std::vector<TrackRow> rows = parse_track_csv(old, "track.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].status, TrackStatus::Gated);
  EXPECT_EQ(rows[0].nis, 250);
  EXPECT_TRUE(std::isnan(rows[0].gate_ratio));
  EXPECT_EQ(rows[0].gate, GateKind::None);
}

// The model bank's track.csv: the model's name in `model` and the IMM's
// modes at the end, read back; a row of CV leaves the modes empty.
TEST(RunFolder, ModelBankRowsReadBackWithTheirModes) {
  std::string text;
  RunCsvWriter files([&](std::string_view t) { text += t; }, [](std::string_view) {},
                     FilterModel::Imm);
  TrackPoint<double> p = point(0.05, TrackStatus::Updated);
  p.filter = FilterModel::Imm;
  p.modes = Vec2(0.25, 0.75);
  files.track(p);
  p.filter = FilterModel::Cv;
  p.modes.setConstant(std::nan(""));
  p.t = 0.1;
  files.track(p);
  files.finish();
  EXPECT_EQ(text.substr(0, text.find('\n')), std::string(kTrackColumns) + ",mode_cv,mode_ct");
  EXPECT_NE(text.find(",imm,"), std::string::npos) << text;
  const std::vector<TrackRow> rows = parse_track_csv(text, "track.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].modes, Vec2(0.25, 0.75));
  EXPECT_TRUE(std::isnan(rows[1].modes.x()));
  // The paper's file, without the columns: the first 21 fields of the row.
  const std::size_t row = text.find('\n') + 1;
  std::size_t end = row;
  for (int field = 0; field < 21; ++field)
    end = text.find(',', end) + 1;
  const std::string paper =
      std::string(kTrackColumns) + "\n" + text.substr(row, end - 1 - row) + "\n";
  const std::vector<TrackRow> old = parse_track_csv(paper, "track.csv");
  ASSERT_EQ(old.size(), 1u);
  EXPECT_TRUE(std::isnan(old[0].modes.y()));
  EXPECT_EQ(old[0].x, rows[0].x);
}

TEST(RunFolder, PredictionsReadBackAsWritten) {
  std::string text;
  RunCsvWriter files([](std::string_view) {}, [&](std::string_view t) { text += t; });
  Prediction a{1.5, 0.5, Vec2(10, -2)};
  a.P << 0.25, 0.0625, 0.0625, 1.5;
  a.source = PredictorKind::Lap;
  Prediction b{1.5, 1.0 / 3, Vec2(10.125, -2.5)};
  b.P << 2, -0.5, -0.5, 3;
  b.source = PredictorKind::ConstantTurn;
  files.prediction(a);
  files.prediction(b);
  files.finish();
  EXPECT_EQ(text,
            "t,horizon,pe,pn,p_ee,p_en,p_nn,source\n"
            "1.500000,0.5,10.000000,-2.000000,0.250000,0.062500,1.500000,lap\n"
            "1.500000,0.3333333333333333,10.125000,-2.500000,2.000000,-0.500000,3.000000,ct\n");
  const std::vector<PredictionRow> rows = parse_predictions_csv(text, "predictions.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].horizon, 1.0 / 3);
  EXPECT_EQ(rows[1].x, Vec2(10.125, -2.5));
  EXPECT_EQ(rows[0].P, a.P);
  EXPECT_EQ(rows[1].source, PredictorKind::ConstantTurn);
  // A file from before covariances and sources: NaN, and the paper's.
  const std::vector<PredictionRow> old =
      parse_predictions_csv("t,horizon,pe,pn\n1,0.5,2,3\n", "old.csv");
  EXPECT_TRUE(std::isnan(old[0].P(0, 0)));
  EXPECT_EQ(old[0].source, PredictorKind::Paper);
}

// Found by fuzzing (tests/fuzz/corpus/run_folder/bad_covariance_cell.run): a
// bad covariance cell threw inside Eigen's comma initializer, whose
// destructor then asserted "too few coefficients" while the exception
// unwound (an abort in any build with assertions); now the cells are read
// first and the one line is all that is left.
TEST(RunFolder, ABadCovarianceCellIsItsOneLineError) {
  const std::string track =
      std::string(kTrackColumns) + "\n0,1,2,0.1,x,0.1,updated,,,,,,,,,,,,,,\n";
  EXPECT_EQ(error([&] { parse_track_csv(track, "track.csv"); }),
            "track.csv:2:5: expected a number for p_en, got 'x'");
  EXPECT_EQ(error([] {
              parse_predictions_csv("t,horizon,pe,pn,p_ee,p_en,p_nn\n1,0.5,2,3,0.1,0,0.1e\n",
                                    "p.csv");
            }),
            "p.csv:2:7: expected a number for p_nn, got '0.1e'");
  EXPECT_EQ(
      error([] { parse_smoothed_csv("t,pe,pn,p_ee,p_en,p_nn\n1,2,3,inf?,0,0.1\n", "s.csv"); }),
      "s.csv:2:4: expected a number for p_ee, got 'inf?'");
}

// Read from a file a chunk at a time: rows across chunk ends, a line longer
// than a chunk, a byte-order mark, CRLF, comments and blank lines, and
// errors at their line in the file whatever the chunk.
TEST(RunFolder, FilesReadInChunksAsWhole) {
  const fs::path dir = fs::temp_directory_path() / ("tsp-run-chunks-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "predictions.csv";
  const std::string long_source(300, ' ');  // trimmed away: a 300-byte cell
  std::ofstream(file, std::ios::binary)
      << "\xEF\xBB\xBFt,horizon,pe,pn,p_ee,p_en,p_nn,source\r\n"
      << "# a comment\n\n"
      << "0.5,1,2.25,-3,0.125,0,0.5,cv\r\n"
      << "0.5,2,4.5,-6," << long_source << "1,0.25,2," << long_source << "ct\n"
      << "1.75,1,10,20,,,,lap";  // no line end at the end
  for (std::size_t chunk :
       {std::size_t{1}, std::size_t{7}, std::size_t{64}, std::size_t{4} << 20}) {
    SCOPED_TRACE(chunk);
    detail::RunTable csv(file, chunk);
    const std::size_t t = csv.column("t"), h = csv.column("horizon"), pe = csv.column("pe"),
                      pee = csv.column("p_ee"), source = csv.column("source");
    std::vector<std::vector<double>> rows;
    std::vector<std::string> sources;
    while (csv.next()) {
      rows.push_back(
          {csv.required_number(t), csv.required_number(h), csv.number(pe), csv.number(pee)});
      sources.emplace_back(csv.text(source));
    }
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0], (std::vector<double>{0.5, 1, 2.25, 0.125}));
    EXPECT_EQ(rows[1], (std::vector<double>{0.5, 2, 4.5, 1}));
    EXPECT_EQ(rows[2][0], 1.75);
    EXPECT_TRUE(std::isnan(rows[2][3]));
    EXPECT_EQ(sources, (std::vector<std::string>{"cv", "ct", "lap"}));
  }
  const std::vector<PredictionRow> read = read_predictions_csv(file);
  ASSERT_EQ(read.size(), 3u);
  EXPECT_EQ(read[1].P(0, 1), 0.25);
  EXPECT_EQ(read[2].source, PredictorKind::Lap);

  // Line 6 of the file, the fifth data row: wherever a chunk ends.
  std::ofstream(file, std::ios::binary) << "t,horizon,pe,pn\n1,1,0,0\n2,1,0,0\n# note\n3,1,0,0\n"
                                        << "4,1,0x1,0\n";
  for (std::size_t chunk : {std::size_t{1}, std::size_t{5}, std::size_t{4} << 20})
    EXPECT_EQ(error([&] { read_predictions_csv(file); }),
              file.string() + ":6:3: expected a number for pe, got '0x1'")
        << chunk;
  std::ofstream(file, std::ios::binary) << "\n\n# only a comment\n";
  EXPECT_EQ(error([&] { detail::RunTable(file, 2); }),
            file.string() + ": empty file; expected a header row");
  EXPECT_EQ(error([&] { read_track_csv(dir / "none.csv"); }),
            (dir / "none.csv").string() + ": no such file");
  EXPECT_EQ(error([&] { read_smoothed_csv(dir); }),
            dir.string() + ": is a folder; expected a file");
  fs::remove_all(dir);
}

TEST(RunFolder, FilesThatAreNotARunsSayWhy) {
  EXPECT_EQ(error([] { parse_track_csv("t,pe,pn\n0,1,2\n", "track.csv"); }),
            "track.csv:1: no column 'p_ee' (not a tsp-filter output?)");
  const std::string header = std::string(kTrackColumns) + "\n";
  const auto with = [&](const std::string& status, const std::string& reset = "",
                        const std::string& gate = "") {
    std::string r = "0,1,2,0.1,0,0.1," + status + "," + reset + ",,,,," + gate + ",,,,,,,,\n";
    return header + r;
  };
  EXPECT_EQ(error([&] { parse_track_csv(with("flying"), "track.csv"); }),
            "track.csv:2:7: expected a status (updated, predicted, gated, reset, lost), found "
            "'flying'");
  EXPECT_EQ(error([&] { parse_track_csv(with("reset", "boredom"), "track.csv"); }),
            "track.csv:2:8: expected a reset cause (first-fix, gap, gated, numerical or empty), "
            "found 'boredom'");
  EXPECT_EQ(error([&] { parse_track_csv(with("gated", "", "luck"), "track.csv"); }),
            "track.csv:2:13: expected a gate (nis, speed, fence or empty), found 'luck'");
  EXPECT_EQ(error([&] { parse_track_csv(header, "track.csv"); }),
            "track.csv: a header without rows");
  EXPECT_EQ(error([&] {
              parse_track_csv(with("updated") + with("updated").substr(header.size()), "track.csv");
            }),
            "track.csv:3:1: time does not increase");
  EXPECT_EQ(
      error([] { parse_predictions_csv("t,horizon,pe,pn\n1,0.5,+2,3\n0,0.5,1,1\n", "p.csv"); }),
      "p.csv:3:1: time goes back");
  EXPECT_EQ(error([] { parse_predictions_csv("t,horizon,pe,pn\n1,0.5,2\n", "p.csv"); }),
            "p.csv:2: expected 4 fields, found 3");

  const fs::path dir = fs::temp_directory_path() / ("tsp-run-folder-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  EXPECT_EQ(error([&] { read_run_tables(dir); }),
            dir.string() + ": not a tsp-filter output folder (no track.csv)");
  std::ofstream(dir / "summary.json") << "{\"tool\": \"tsp-report\"}";
  EXPECT_EQ(error([&] { read_run_summary(dir); }),
            (dir / "summary.json").string() +
                ": not a tsp-filter summary (expected \"tool\": \"tsp-filter\" and \"input\": "
                "the log path)");
  std::ofstream(dir / "summary.json") << "{not json";
  // Where, as every reader says it: "n" may begin null, the 'o' at line 1,
  // column 3 can begin nothing.
  const std::string not_json = error([&] { read_run_summary(dir); });
  EXPECT_NE(not_json.find("summary.json:1:3: not JSON: syntax error while parsing object key"),
            std::string::npos)
      << not_json;
  // No config.toml: the defaults (a run from before config.toml).
  EXPECT_EQ(read_run_config(dir).settings.R, FilterSettings{}.R);
  std::ofstream(dir / "config.toml") << "r-ee=0.5\nr-nn=0.7\n";
  EXPECT_EQ(read_run_config(dir).settings.R, (Mat2() << 0.5, 0, 0, 0.7).finished());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tsp
