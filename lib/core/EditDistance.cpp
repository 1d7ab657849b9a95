#include "core/EditDistance.h"

#include <algorithm>
#include <cctype>
#include <numeric>

namespace spindrift {

std::size_t editDistance(std::string_view a, std::string_view b) {
    // Three rolling rows of the dynamic programme: the transposition term looks two back.
    const std::size_t n = b.size();
    std::vector<std::size_t> prev2(n + 1), prev(n + 1), cur(n + 1);
    std::iota(prev.begin(), prev.end(), std::size_t{0});
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= n; ++j) {
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
                cur[j] = std::min(cur[j], prev2[j - 2] + 1);
            }
        }
        std::swap(prev2, prev);
        std::swap(prev, cur);
    }
    return prev[n];
}

namespace {

bool equalsIgnoringCase(std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) ==
                      std::tolower(static_cast<unsigned char>(y));
           });
}

bool prefixMatch(std::string_view a, std::string_view b) {
    if (a.size() > b.size()) {
        std::swap(a, b);
    }
    return a.size() >= 3 && b.substr(0, a.size()) == a;
}

/// `a` is `b` with letters left out, first letter kept, at least 3 letters long.
bool abbreviates(std::string_view a, std::string_view b) {
    if (a.size() < 3 || a.size() >= b.size() || a.front() != b.front()) {
        return false;
    }
    std::size_t i = 0;
    for (char c : b) {
        if (i < a.size() && a[i] == c) {
            ++i;
        }
    }
    return i == a.size();
}

}  // namespace

std::string closestMatch(std::string_view word, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t bestScore = static_cast<std::size_t>(-1);
    const std::size_t limit = word.size() / 3;
    for (const std::string& c : candidates) {
        if (c == word) {
            continue;
        }
        const std::size_t d = editDistance(word, c);
        // A case-only difference or a truncated name (maxIter / maxIterations) is a likelier
        // typo than anything within the edit limit; an abbreviation (cubc / cubicSpline) is
        // less likely, but still worth a suggestion when nothing closer exists.
        std::size_t score;
        if (equalsIgnoringCase(word, c) || prefixMatch(word, c)) {
            score = 0;
        } else if (d <= limit) {
            score = d;
        } else if (abbreviates(word, c)) {
            score = 1000 + d;
        } else {
            continue;
        }
        if (score < bestScore) {
            best = c;
            bestScore = score;
        }
    }
    return best;
}

std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates) {
    const std::string m = closestMatch(word, candidates);
    return m.empty() ? std::string{} : " (did you mean '" + m + "'?)";
}

std::string unknownNameMessage(std::string_view word, std::vector<std::string> valid) {
    std::sort(valid.begin(), valid.end());
    std::string list;
    for (const std::string& n : valid) {
        list += (list.empty() ? "" : ", ") + n;
    }
    std::string shown;
    for (char c : word) {
        shown += c == '\n' ? ' ' : c;
    }
    return "unknown '" + shown + "'; valid: " + (list.empty() ? "(none)" : list) +
           didYouMean(word, valid);
}

}  // namespace spindrift
