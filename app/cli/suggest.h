#pragma once
/// "Did you mean ...?" for the command line: the nearest known name to a mistyped one.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace teleop::app {

/// The optimal-string-alignment distance between a and b: the fewest single-character insertions,
/// deletions, substitutions and swaps of two adjacent characters that turn a into b (Damerau's
/// edit operations, no substring edited twice). EditDistance("rnu", "run") == 1.
std::size_t EditDistance(std::string_view a, std::string_view b);

/// The name in `names` nearest to `word`, or "" if none is near enough to be what was meant: at
/// most 2 edits, or a third of the longer name for names of 9 or more characters. Ties go to the
/// earlier name.
std::string NearestName(std::string_view word, const std::vector<std::string>& names);

}  // namespace teleop::app
