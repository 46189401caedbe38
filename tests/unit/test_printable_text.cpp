// What messages print (issue #20): text from files and users made safe for one terminal line,
// and byte sizes readable at any magnitude.
#include <gtest/gtest.h>

#include "core/io/printable_text.h"
#include "core/sim/memory_estimate.h"

namespace bubblesim {
namespace {

TEST(TestPrintableText, EscapesControlsAndWhatIsNoUtf8) {
  EXPECT_EQ(printableText("plain text"), "plain text");
  EXPECT_EQ(printableText("a\x1b[2Jb\n"), "a\\x1b[2Jb\\x0a");
  EXPECT_EQ(printableText("bl\xc3\xa4schen \xe6\x97\xa5"), "bl\xc3\xa4schen \xe6\x97\xa5");
  EXPECT_EQ(printableText("\xc2\x9b"), "\\xc2\\x9b");          // C1 control CSI
  EXPECT_EQ(printableText("\xe0\x80\x9b"), "\\xe0\\x80\\x9b");  // overlong ESC
  EXPECT_EQ(printableText("\xed\xa0\x80"), "\\xed\\xa0\\x80");  // a UTF-16 surrogate
  EXPECT_EQ(printableText("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");  // past U+10FFFF
  EXPECT_EQ(printableText("\xf6"), "\\xf6");
}

TEST(TestPrintableText, ByteSizesAreReadableAtAnyMagnitude) {
  EXPECT_EQ(formatBytes(512), "512 B");
  EXPECT_EQ(formatBytes(1000 * 1024.0), "1000.00 KiB");
  EXPECT_EQ(formatBytes(1.5 * 1024 * 1024 * 1024), "1.50 GiB");
  EXPECT_EQ(formatBytes(96.93 * 1152921504606846976.0), "96.93 EiB");
  EXPECT_EQ(formatBytes(4.35e10 * 1152921504606846976.0), "4.35e+10 EiB");
}

}  // namespace
}  // namespace bubblesim
