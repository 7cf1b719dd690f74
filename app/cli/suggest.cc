#include "app/cli/suggest.h"

#include <algorithm>

namespace teleop::app {

std::size_t EditDistance(std::string_view a, std::string_view b) {
  // d[i][j]: the distance between a's first i and b's first j characters, three rows kept
  const std::size_t n = b.size();
  std::vector<std::size_t> before(n + 1), previous(n + 1), current(n + 1);
  for (std::size_t j = 0; j <= n; ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= n; ++j) {
      const std::size_t substitution = a[i - 1] == b[j - 1] ? 0 : 1;
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + substitution});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        current[j] = std::min(current[j], before[j - 2] + 1);
      }
    }
    std::swap(before, previous);
    std::swap(previous, current);
  }
  return previous[n];
}

std::string NearestName(std::string_view word, const std::vector<std::string>& names) {
  std::string nearest;
  std::size_t best = 0;
  for (const std::string& name : names) {
    const std::size_t distance = EditDistance(word, name);
    const std::size_t longer = std::max(word.size(), name.size());
    const std::size_t allowed = std::max<std::size_t>(2, longer / 3);
    if (distance == 0 || distance > allowed || 2 * distance >= longer) continue;
    if (nearest.empty() || distance < best) {
      nearest = name;
      best = distance;
    }
  }
  return nearest;
}

}  // namespace teleop::app
