#include "ddmr/runtime/thread_failure.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <thread>

namespace ddmr::runtime {
namespace {

TEST(ThreadFailure, ABodyThatReturnsIsNoFailure) {
  ThreadFailure f;
  int ran = 0;
  EXPECT_TRUE(f.guard([&] { ++ran; }, [] { return 1.0; }));
  EXPECT_EQ(ran, 1);
  EXPECT_FALSE(f.failed());
  EXPECT_STREQ(f.what(), "");
  EXPECT_LT(f.at_s(), 0.0);
}

TEST(ThreadFailure, AnEscapingExceptionIsRecordedWithItsTimeInsteadOfTerminating) {
  ThreadFailure f;
  // On a thread of its own, as in run_session: an exception escaping a std::thread's body
  // would be std::terminate, and this test would die of SIGABRT.
  std::thread t([&] {
    (void)f.guard([] { throw std::runtime_error("DDS participant lost"); }, [] { return 3.25; });
  });
  t.join();
  EXPECT_TRUE(f.failed());
  EXPECT_STREQ(f.what(), "DDS participant lost");
  EXPECT_DOUBLE_EQ(f.at_s(), 3.25);
}

TEST(ThreadFailure, AnythingThrownIsCaughtAndTheFirstFailureIsKept) {
  ThreadFailure f;
  EXPECT_FALSE(f.guard([] { throw 42; }, [] { return 1.0; }));
  EXPECT_FALSE(f.guard([] { throw std::logic_error("second"); }, [] { return 2.0; }));
  EXPECT_STREQ(f.what(), "an exception that is not a std::exception");
  EXPECT_DOUBLE_EQ(f.at_s(), 1.0);
}

TEST(ThreadFailure, TheTextIsOnePrintableLine) {
  // An exception's text may carry what a peer sent (a participant's name): escaped, cut.
  ThreadFailure f;
  const std::string hostile = "bad\n\x1b[2Jname" + std::string(1000, 'x');
  EXPECT_FALSE(f.guard([&] { throw std::runtime_error(hostile); }, [] { return 0.5; }));
  const std::string what = f.what();
  EXPECT_EQ(what.rfind("bad\\x0a\\x1b[2Jname", 0), 0u) << what;
  EXPECT_LT(what.size(), ThreadFailure::kTextBytes);
  EXPECT_EQ(what.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace ddmr::runtime
