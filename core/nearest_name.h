// Suggestions for a mistyped name: the candidate nearest by edit distance, if any is close.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace quadtune {

// Levenshtein distance: the fewest insertions, deletions and substitutions from a to b.
std::size_t edit_distance(const std::string& a, const std::string& b);

// The first of `candidates` nearest to `name`, or "" when none is within
// max(2, |name| / 3) edits (a guess that far off helps nobody).
std::string nearest_name(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace quadtune
