// "Did you mean": the closest of a list of expected names to a mistyped one, for messages
// about unknown subcommands, options and case-file keys. Used by constraints/ (unknown keys)
// and cli/ (subcommands, options). Depends on nothing but the standard library.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ccert::model {

/// The optimal-string-alignment (restricted Damerau–Levenshtein) distance between `a` and
/// `b`: the fewest insertions, deletions, substitutions and transpositions of adjacent bytes
/// that turn one into the other (no substring edited twice). Exact; O(|a| |b|).
int EditDistance(std::string_view a, std::string_view b);

/// The candidate closest to `word` by EditDistance, when it is close enough to be a typo: at
/// most 2 edits and at most a third of the longer name (rounded down), so that "dx" does not
/// suggest "dt" nor "x" suggest "q". Ties go to the first candidate in order; an exact match
/// is not a suggestion (nullopt), nor is an empty word.
std::optional<std::string> ClosestName(std::string_view word,
                                       const std::vector<std::string_view>& candidates);

/// "did you mean 'NAME'?" for ClosestName's answer, "" when there is none: the one wording of
/// suggestions in messages.
std::string DidYouMean(std::string_view word, const std::vector<std::string_view>& candidates);

}  // namespace ccert::model
