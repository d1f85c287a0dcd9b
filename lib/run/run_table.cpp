#include "run/run_table.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace tsp::detail {

RunTable::RunTable(std::string_view text, const std::string& name) : name_(name), csv_(text, name) {
  read_header();
}

RunTable::RunTable(const fs::path& file, std::size_t chunk)
    : name_(file.string()),
      csv_(std::string_view(), name_),
      chunk_(std::max<std::size_t>(chunk, 1)) {
  // The errors of read_file(), which read these files whole before.
  std::error_code ec;
  if (!fs::exists(file, ec)) throw InputError(name_, 0, 0, "no such file");
  if (fs::is_directory(file, ec)) throw InputError(name_, 0, 0, "is a folder; expected a file");
  file_ = std::fopen(file.c_str(), "rb");
  if (!file_) throw InputError(name_, 0, 0, std::string("cannot open: ") + std::strerror(errno));
  const auto size = fs::file_size(file, ec);
  file_size_ = ec ? 0 : static_cast<std::size_t>(size);
  at_end_ = false;
  try {
    refill();
    read_header();
  } catch (...) {
    std::fclose(file_);
    throw;
  }
}

RunTable::~RunTable() {
  if (file_) std::fclose(file_);
}

void RunTable::read_header() {
  if (!next_line()) throw InputError(name_, 0, 0, "empty file; expected a header row");
  for (std::string_view c : csv_.cells())
    header_names_.emplace_back(c);
  header_.assign(header_names_.begin(), header_names_.end());
  header_line_ = csv_.line();
}

bool RunTable::refill() {
  if (at_end_) return false;
  // Keep the unfinished line, then read until the buffer holds a line end
  // (or the file ends).
  const std::size_t lines_before = csv_.line();
  std::memmove(buf_.data(), buf_.data() + piece_size_, carry_);
  std::size_t have = carry_;
  std::size_t piece = 0;
  while (true) {
    // A chunk, or what is left of the file when that is less (and a byte
    // more, to see its end): a small file does not take a 4 MiB buffer.
    std::size_t step = chunk_;
    if (file_size_ > 0) {
      const std::size_t read_so_far = consumed_ + have;
      const std::size_t left = file_size_ > read_so_far ? file_size_ - read_so_far : 0;
      step = std::clamp<std::size_t>(left + 1, std::min<std::size_t>(chunk_, 4096), chunk_);
    }
    if (buf_.size() < have + step) buf_.resize(have + step);
    const std::size_t got = std::fread(buf_.data() + have, 1, buf_.size() - have, file_);
    if (got == 0) {
      if (std::ferror(file_)) throw InputError(name_, 0, 0, "read failed");
      at_end_ = true;
      piece = have;  // the last line, without its line end
      break;
    }
    const std::size_t from = have;
    have += got;
    const std::string_view read(buf_.data() + from, got);
    if (const std::size_t nl = read.rfind('\n'); nl != std::string_view::npos) {
      piece = from + nl + 1;
      break;
    }
  }
  consumed_ += piece;
  piece_size_ = piece;
  carry_ = have - piece;
  const std::string_view text(buf_.data(), piece);
  // The first chunk as CsvReader reads a whole file (a byte-order mark
  // skipped); the others as pieces, their lines counted on.
  if (lines_before == 0 && consumed_ == piece)
    csv_ = CsvReader(text, name_);
  else
    csv_ = CsvReader(text, name_, ',', lines_before);
  return true;
}

bool RunTable::next_line() {
  while (!csv_.next())
    if (!file_ || !refill()) return false;
  return true;
}

std::size_t RunTable::column(std::string_view col, bool required) const {
  const auto it = std::find(header_.begin(), header_.end(), col);
  if (it != header_.end()) return static_cast<std::size_t>(it - header_.begin());
  if (required)
    throw InputError(name_, header_line_, 0,
                     std::string("no column '").append(col).append("' (not a tsp-filter output?)"));
  return kAbsent;
}

bool RunTable::next() {
  if (!next_line()) return false;
  if (csv_.size() != header_.size())
    csv_.fail(0, "expected " + std::to_string(header_.size()) + " fields, found " +
                     std::to_string(csv_.size()));
  return true;
}

std::size_t RunTable::rows_hint() const {
  if (!file_) return csv_.lines_left();
  // The rest of this chunk, and the rest of the file at this chunk's bytes
  // a line, a tenth more as later rows may be shorter (room reserved and
  // never filled is never touched, so costs no memory).
  const std::string_view piece(buf_.data(), piece_size_);
  const auto lines = static_cast<std::size_t>(std::count(piece.begin(), piece.end(), '\n'));
  const std::size_t per_line =
      std::max<std::size_t>(piece_size_ / std::max<std::size_t>(lines, 1), 1);
  const std::size_t left = file_size_ > consumed_ ? file_size_ - consumed_ : 0;
  return csv_.lines_left() + left / per_line / 10 * 11 + 1;
}

}  // namespace tsp::detail
