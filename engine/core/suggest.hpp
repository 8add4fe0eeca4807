// "Did you mean": the closest of some names to a misspelt one, by edit distance. Config keys
// (engine/config) and the command line (app/main.cpp) share it.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

namespace aggfit {

// Levenshtein distance: insertions, deletions and substitutions of one character.
inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// The candidate closest to `word` within `below` edits (empty if none is; ties: the first).
inline std::string closest(const std::string& word, const std::vector<std::string>& candidates,
                           std::size_t below = 3) {
  std::string best;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < below) below = d, best = c;
  }
  return best;
}

}  // namespace aggfit
