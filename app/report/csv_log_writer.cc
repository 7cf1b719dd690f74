#include "app/report/csv_log_writer.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

namespace teleop::app {
namespace {

constexpr std::size_t kMaxNumberChars = 32;

// Writes `value` at `p`; returns the end. Room for kMaxNumberChars is guaranteed by the caller.
char* PutNumber(double value, char* p) {
  if (std::isnan(value)) return std::strcpy(p, "nan") + 3;
  if (std::isinf(value)) return value > 0 ? std::strcpy(p, "inf") + 3 : std::strcpy(p, "-inf") + 4;
  return std::to_chars(p, p + kMaxNumberChars, value).ptr;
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
  // format the whole row into the preallocated line, then write it at once
  char* p = line_.data();
  for (std::size_t i = 0; i < count; ++i) {
    if (i) *p++ = ',';
    p = PutNumber(values[i], p);
  }
  *p++ = '\n';
  const std::size_t n = static_cast<std::size_t>(p - line_.data());
  if (background_) {
    background_->Append(line_.data(), n);
  } else if (std::fwrite(line_.data(), 1, n, file_.stream()) != n) {
    throw OutputError(file_.path() + ": write failed (" + std::strerror(errno) + ")");
  }
  ++rows_;
}

void CsvLogWriter::WriteInBackground() {
  if (!background_) background_ = std::make_unique<BackgroundWriter>(file_.stream());
}

void CsvLogWriter::Commit() {
  if (background_ && !background_->Finish()) {
    throw OutputError(file_.path() + ": write failed (" +
                      std::strerror(background_->error_number()) + ")");
  }
  file_.Commit();
}

}  // namespace teleop::app
