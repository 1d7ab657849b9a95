#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace spindrift {

/// Optimal-string-alignment distance between `a` and `b`: the fewest insertions, deletions,
/// substitutions and transpositions of adjacent characters that turn one into the other
/// (Damerau 1964; the restricted form, as in most spell checkers). Case-sensitive.
std::size_t editDistance(std::string_view a, std::string_view b);

/// The candidate closest to `word` by editDistance, or "" when none is close enough to be a
/// plausible typo: at most |word| / 3 edits (none for one- and two-letter words), or a
/// case-insensitive match, or one a prefix of the other with at least 3 characters in common, or
/// else an abbreviation (the word's letters in order within the candidate, first letter equal,
/// `cubc` for `cubicSpline`).
std::string closestMatch(std::string_view word, const std::vector<std::string>& candidates);

/// " (did you mean 'x'?)" for closestMatch, or "".
std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates);

/// The one message for a name that is not among `valid` (a registry's models, a keyword's
/// choices): "unknown 'x'; valid: a, b, c (did you mean 'b'?)", the names sorted, `word`
/// on one line whatever it holds.
std::string unknownNameMessage(std::string_view word, std::vector<std::string> valid);

}  // namespace spindrift
