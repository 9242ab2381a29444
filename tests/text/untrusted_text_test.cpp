#include "ddmr/text/untrusted_text.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ddmr::text {
namespace {

TEST(UntrustedText, PrintableAsciiIsKept) {
  EXPECT_EQ(escaped("robot-01 e=1.5 mm"), "robot-01 e=1.5 mm");
  EXPECT_TRUE(is_plain("robot-01 e=1.5 mm"));
}

TEST(UntrustedText, TerminalControlBytesBecomeHex) {
  // The forged title and line-erase of the issue: ESC ] 0 ; ... BEL ESC [ 2 K CR.
  const std::string forged = "\x1b]0;x\a\x1b[2K\restop";
  EXPECT_EQ(escaped(forged), "\\x1b]0;x\\x07\\x1b[2K\\x0destop");
  EXPECT_FALSE(is_plain(forged));
  EXPECT_EQ(escaped(std::string("a\nb\0c", 5)), "a\\x0ab\\x00c");
  EXPECT_EQ(escaped("\x7f\xc3\xa9"), "\\x7f\\xc3\\xa9");  // DEL and UTF-8 bytes alike
}

TEST(UntrustedText, QuoteAndBackslashCannotCloseAField) {
  // `text="..."` stays one field whatever the text holds.
  EXPECT_EQ(escaped(R"(a" accepted from "x\)"), R"(a\" accepted from \"x\\)");
}

TEST(UntrustedText, PrintableKeepsQuotesButNothingATerminalObeys) {
  EXPECT_EQ(printable("seq=1 from \"/CN=op1\" accepted\r\x1b[2K"),
            "seq=1 from \"/CN=op1\" accepted\\x0d\\x1b[2K");
  EXPECT_EQ(printable("a\\b"), "a\\\\b");  // the escape character itself stays unambiguous
  EXPECT_EQ(printable(std::string(300, '"'), 10), "\"\"\"\"\"\"\"...");
}

TEST(UntrustedText, LongInputIsCutAtAWholeEscapeAndMarked) {
  const std::string id(4096, 'a');
  const std::string e = escaped(id, 16);
  EXPECT_EQ(e, "aaaaaaaaaaaaa...");
  EXPECT_EQ(e.size(), 16u);
  // A cut never splits "\xHH".
  EXPECT_EQ(escaped(std::string(10, '\x01'), 12), "\\x01\\x01...");
  // Exactly at the cap: nothing cut, no mark.
  EXPECT_EQ(escaped("abcd", 4), "abcd");
}

TEST(UntrustedText, BufferFormMatchesAndTerminates) {
  char buf[8];
  EXPECT_STREQ(escape_into("\x1b[2Kxyz", buf, sizeof buf), "\\x1b...");
  EXPECT_STREQ(escape_into("ok", buf, sizeof buf), "ok");
  char one[1];
  EXPECT_STREQ(escape_into("abc", one, sizeof one), "");
}

// What escaped() writes is recognised, so that text escaped where it entered is printed once;
// a bare quote, a lone or unknown escape, or a control byte is not.
TEST(UntrustedText, EscapedOutputIsRecognisedAndNothingElse) {
  for (const std::string& raw : {std::string("\x1b]0;x\a\x1b[2K\r\"a\" \\"),
                                 std::string(300, '\x01'), std::string("plain"), std::string()}) {
    EXPECT_TRUE(is_escaped(escaped(raw))) << escaped(raw);
  }
  EXPECT_TRUE(is_escaped(R"(CN=a\"b\x1b\\)"));
  for (const char* not_escaped :
       {"a\"b", R"(a\\")", "a\\", R"(\x1)", R"(\x1B)", R"(\n)", "a\rb", "\x7f"}) {
    EXPECT_FALSE(is_escaped(not_escaped)) << not_escaped;
  }
}

}  // namespace
}  // namespace ddmr::text
