#include "app/report/csv_log_writer.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <utility>

namespace teleop::app {
namespace {

constexpr std::size_t kMaxNumberChars = 32;

// Writes `value` at `p`; returns the end. Room for kMaxNumberChars is guaranteed by the caller.
char* PutNumber(double value, char* p) {
  if (std::isnan(value)) return std::strcpy(p, "nan") + 3;
  if (std::isinf(value)) return value > 0 ? std::strcpy(p, "inf") + 3 : std::strcpy(p, "-inf") + 4;
  return std::to_chars(p, p + kMaxNumberChars, value).ptr;
}

// Writes one row of `count` values and its newline at `p`; returns the end. Room for
// count * (kMaxNumberChars + 1) + 1 characters is guaranteed by the caller.
char* PutRow(const double* values, std::size_t count, char* p) {
  for (std::size_t i = 0; i < count; ++i) {
    if (i) *p++ = ',';
    p = PutNumber(values[i], p);
  }
  *p++ = '\n';
  return p;
}

}  // namespace

void AppendNumber(double value, std::string* out) {
  char buffer[kMaxNumberChars];
  out->append(buffer, PutNumber(value, buffer));
}

CsvLogWriter::CsvLogWriter(const std::string& path, std::vector<std::string> columns)
    : file_(path),
      columns_(std::move(columns)),
      line_(columns_.size() * (kMaxNumberChars + 1) + 2) {
  std::string header;
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i].find_first_of(",\"\n") != std::string::npos) {
      throw OutputError(path + ": column name '" + columns_[i] + "' needs quoting");
    }
    header += (i ? "," : "") + columns_[i];
  }
  header += '\n';
  file_.Write(header);
}

void CsvLogWriter::WriteRow(const double* values, std::size_t count) {
  if (count != columns_.size()) {
    throw OutputError(file_.path() + ": row of " + std::to_string(count) + " values for " +
                      std::to_string(columns_.size()) + " columns");
  }
  if (background_) {
    // the numbers as they are; the writer thread formats them and shows them to the observer
    // (WriteInBackground)
    background_->Append(reinterpret_cast<const char*>(values), count * sizeof(double));
    ++rows_;
    return;
  }
  // format the whole row into the preallocated line, then write it at once
  const std::size_t n =
      static_cast<std::size_t>(PutRow(values, count, line_.data()) - line_.data());
  if (std::fwrite(line_.data(), 1, n, file_.stream()) != n) {
    throw OutputError(file_.path() + ": write failed (" + std::strerror(errno) + ")");
  }
  if (observer_) observer_(values, count);
  ++rows_;
}

void CsvLogWriter::WriteInBackground() {
  if (background_ || columns_.empty()) return;
  // a chunk holds whole rows of raw doubles (BackgroundWriter hands over whole Appends); each is
  // copied out before it is read, as a chunk's bytes need not be aligned for a double
  const std::size_t count = columns_.size();
  const std::size_t row_bytes = count * sizeof(double);
  const std::size_t max_row_chars = count * (kMaxNumberChars + 1) + 1;
  auto encoder = [count, row_bytes, max_row_chars, row = std::vector<double>(count),
                  observer = observer_](const std::vector<char>& appended,
                                        std::vector<char>* text) mutable {
    const std::size_t rows = appended.size() / row_bytes;
    text->resize(rows * max_row_chars);
    char* p = text->data();
    for (std::size_t r = 0; r < rows; ++r) {
      std::memcpy(row.data(), appended.data() + r * row_bytes, row_bytes);
      p = PutRow(row.data(), count, p);
      if (observer) observer(row.data(), count);
    }
    text->resize(static_cast<std::size_t>(p - text->data()));
  };
  background_ = std::make_unique<BackgroundWriter>(file_.stream(), std::move(encoder));
}

void CsvLogWriter::Commit() {
  if (background_ && !background_->Finish()) {
    throw OutputError(file_.path() + ": write failed (" +
                      std::strerror(background_->error_number()) + ")");
  }
  file_.Commit();
}

}  // namespace teleop::app
