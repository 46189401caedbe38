// \brief Messages a person reads: a word longer than kLongestWord characters (a path, a number
// someone pasted) keeps its start and end around "...", and control characters or bytes that
// are not UTF-8 (from a damaged file or a pasted name) are shown as \xNN, so one line stays one
// readable line.
#pragma once

#include <cstddef>
#include <string>

#include "core/io/printable_text.h"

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
  return printableText(out);
}

}  // namespace bubblesim
