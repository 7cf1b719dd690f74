#pragma once
// Helpers shared by the libFuzzer drivers of the file parsers: a scratch directory of the fuzzing
// process's own, and the checks on an error message's position (the parsers' headers promise
// "file:line:column: key: ..." or "file:line: ...").

#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace teleop::app::fuzz {

/// Prints `what` (and the offending message) and aborts: libFuzzer keeps the input as crash-*.
[[noreturn]] inline void Finding(const std::string& what, const std::string& message = "") {
  std::fprintf(stderr, "\nFUZZ FINDING: %s\n  message: %s\n", what.c_str(), message.c_str());
  std::abort();
}

/// A directory for this process's files (under TMPDIR or /tmp), removed at exit.
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern =
        std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/teleop_fuzz_XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) Finding("cannot make a scratch directory");
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(ScratchDir(), ec);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

/// Writes `size` bytes to `path` (replacing it).
inline void WriteBytes(const std::filesystem::path& path, const std::uint8_t* data,
                       std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) Finding("cannot write " + path.string());
}

/// The number of lines a reader can count in `text` (the line after a final newline included).
inline long LineCount(const std::string& text) {
  long lines = 1;
  for (const char c : text) lines += c == '\n';
  return lines;
}

/// Reads "N:" at `*at` of `s` (N a decimal number >= 1); false if there is none.
inline bool ReadPositive(const std::string& s, std::size_t* at, long* value) {
  std::size_t i = *at;
  long n = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])) && n < 100000000) {
    n = n * 10 + (s[i++] - '0');
  }
  if (i == *at || i >= s.size() || s[i] != ':' || n < 1) return false;
  *value = n;
  *at = i + 1;
  return true;
}

/// If `message` starts with "<file>:LINE:" (and ":COLUMN:" when `column`), followed by a space,
/// checks that LINE is a line of `text` and returns true; false if it starts with "<file>: "; any
/// other start is a finding.
inline bool CheckPosition(const std::string& message, const std::string& file,
                          const std::string& text, bool column) {
  if (message.compare(0, file.size() + 1, file + ":") != 0) {
    Finding("the error does not start with the file name " + file, message);
  }
  std::size_t at = file.size() + 1;
  if (message.compare(at, 1, " ") == 0) return false;
  long line = 0, col = 0;
  if (!ReadPositive(message, &at, &line) || (column && !ReadPositive(message, &at, &col)) ||
      message.compare(at, 1, " ") != 0) {
    Finding(std::string("the error's position is not ") +
                (column ? "file:line:column: " : "file:line: "),
            message);
  }
  if (line > LineCount(text)) Finding("the error names a line past the end of the input", message);
  return true;
}

/// True if `s` at `at` is a dotted key ("haptics.deadband_m", "variants[2].name") followed by ": ".
inline bool StartsWithDottedKey(const std::string& s, std::size_t at) {
  std::size_t i = at;
  while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_' ||
                          s[i] == '.' || s[i] == '[' || s[i] == ']')) {
    ++i;
  }
  return i > at && s.compare(i, 2, ": ") == 0;
}

}  // namespace teleop::app::fuzz
