#include "model/spelling.h"

#include <algorithm>

namespace ccert::model {

int EditDistance(std::string_view a, std::string_view b) {
  const size_t n = a.size(), m = b.size();
  // Three rows of the dynamic programme: i - 2, i - 1, i.
  std::vector<int> before(m + 1), previous(m + 1), current(m + 1);
  for (size_t j = 0; j <= m; ++j) previous[j] = static_cast<int>(j);
  for (size_t i = 1; i <= n; ++i) {
    current[0] = static_cast<int>(i);
    for (size_t j = 1; j <= m; ++j) {
      const int substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      int best = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        best = std::min(best, before[j - 2] + 1);
      current[j] = best;
    }
    std::swap(before, previous);
    std::swap(previous, current);
  }
  return previous[m];
}

std::optional<std::string> ClosestName(std::string_view word,
                                       const std::vector<std::string_view>& candidates) {
  if (word.empty()) return std::nullopt;
  std::optional<std::string> best;
  int best_distance = 0;
  for (std::string_view candidate : candidates) {
    const int distance = EditDistance(word, candidate);
    if (distance == 0) return std::nullopt;
    const int longer = static_cast<int>(std::max(word.size(), candidate.size()));
    const int allowed = std::min(2, longer / 3);
    if (distance > allowed) continue;
    if (!best || distance < best_distance) {
      best = std::string(candidate);
      best_distance = distance;
    }
  }
  return best;
}

std::string DidYouMean(std::string_view word, const std::vector<std::string_view>& candidates) {
  const std::optional<std::string> name = ClosestName(word, candidates);
  return name ? "did you mean '" + *name + "'?" : std::string();
}

}  // namespace ccert::model
