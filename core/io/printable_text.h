// \brief Text that came from a file or a user, made safe to print on one terminal line: control
// characters (an ANSI escape, a newline, a NUL, and the C1 controls U+0080 to U+009F, whose
// U+009B some terminals take for an escape) and bytes that are not UTF-8 are written as \xNN;
// other UTF-8 (a path in any language) is kept. `info` prints metadata through it, and every
// error and warning line goes through it (apps/bubblesim/message_text.h).
#pragma once

#include <cstdio>
#include <string>

namespace bubblesim {

// The length of the printable UTF-8 sequence at text[i] (2 to 4 bytes), or 0 if none starts
// there.
inline std::size_t utf8SequenceLength(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  const std::size_t length = lead >= 0xF0 && lead <= 0xF4   ? 4
                             : lead >= 0xE0                 ? 3
                             : lead >= 0xC2 && lead <= 0xDF ? 2
                                                            : 0;
  if (length == 0 || lead > 0xF4 || i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k)
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
  const unsigned char second = byte(i + 1);
  if (lead == 0xC2 && second < 0xA0) return 0;  // a C1 control: escaped byte by byte
  // RFC 3629: no overlong forms, no surrogates, nothing past U+10FFFF.
  if ((lead == 0xE0 && second < 0xA0) || (lead == 0xED && second > 0x9F) ||
      (lead == 0xF0 && second < 0x90) || (lead == 0xF4 && second > 0x8F))
    return 0;
  return length;
}

inline std::string printableText(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
      ++i;
    } else if (const std::size_t length = c >= 0x80 ? utf8SequenceLength(text, i) : 0) {
      out.append(text, i, length);
      i += length;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      out += escaped;
      ++i;
    }
  }
  return out;
}

}  // namespace bubblesim
