// \brief Messages a person reads: a word longer than kLongestWord characters (a path, a number
// someone pasted) keeps its start and end around "...", so one line stays one line.
#pragma once

#include <cstddef>
#include <string>

namespace bubblesim {

inline constexpr std::size_t kLongestWord = 160;

inline std::string readableMessage(const std::string& text) {
  std::string out;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t space = text.find(' ', start);
    const std::size_t end = space == std::string::npos ? text.size() : space;
    const std::size_t length = end - start;
    if (length > kLongestWord) {
      const std::size_t keep = kLongestWord / 2 - 2;
      out += text.substr(start, keep) + "..." + text.substr(end - keep, keep);
    } else {
      out += text.substr(start, length);
    }
    if (space == std::string::npos) break;
    out += ' ';
    start = space + 1;
  }
  return out;
}

}  // namespace bubblesim
