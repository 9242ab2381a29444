#include "ddmr/rt/rt_thread.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace ddmr::rt {
namespace {

bool fifo_permitted() {
  // Root (CAP_SYS_NICE) or a large enough RLIMIT_RTPRIO.
  rlimit lim{};
  getrlimit(RLIMIT_RTPRIO, &lim);
  return geteuid() == 0 || lim.rlim_cur >= 10;
}

TEST(RtThread, NamesAndRunsTheBody) {
  ThreadSpec spec;
  spec.name = "ddmr-test-worker-long-name";
  std::atomic<bool> ran{false};
  char name[16] = {};
  RtThread t(
      spec,
      [&] {
        pthread_getname_np(pthread_self(), name, sizeof name);
        ran = true;
      },
      false);
  t.join();
  EXPECT_TRUE(ran);
  EXPECT_STREQ(name, "ddmr-test-worke");  // 15 characters kept
  EXPECT_FALSE(t.report().realtime);
  EXPECT_TRUE(t.report().warning.empty());
}

TEST(RtThread, FifoWhenPermittedOtherwiseAWarning) {
  ThreadSpec spec;
  spec.name = "ddmr-fifo";
  spec.policy = SchedPolicy::kFifo;
  spec.priority = 10;
  int policy = -1;
  sched_param param{};
  RtThread t(
      spec, [&] { pthread_getschedparam(pthread_self(), &policy, &param); }, false);
  t.join();
  if (fifo_permitted()) {
    EXPECT_TRUE(t.report().realtime);
    EXPECT_EQ(policy, SCHED_FIFO);
    EXPECT_EQ(param.sched_priority, 10);
  } else {
    EXPECT_FALSE(t.report().realtime);
    EXPECT_EQ(policy, SCHED_OTHER);
    EXPECT_NE(t.report().warning.find("SCHED_FIFO priority 10 refused"), std::string::npos);
  }
}

// In a child process without CAP_SYS_NICE and with RLIMIT_RTPRIO = 0: the thread starts at
// normal priority with a warning, or RtError when real time is required.
TEST(RtThread, RefusedRealTimeInAnUnprivilegedChild) {
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    rlimit zero{0, 0};
    setrlimit(RLIMIT_RTPRIO, &zero);
    if (geteuid() == 0 && setuid(65534) != 0) {  // nobody: drops CAP_SYS_NICE
      _exit(10);
    }
    ThreadSpec spec;
    spec.policy = SchedPolicy::kFifo;
    spec.priority = 80;
    int code = 0;
    {
      RtThread t(
          spec, [] {}, false);
      t.join();
      if (t.report().realtime || t.report().warning.find("refused") == std::string::npos) {
        code |= 1;
      }
    }
    try {
      RtThread t(
          spec, [] {}, true);
      code |= 2;  // should have thrown
    } catch (const RtError& e) {
      if (std::strstr(e.what(), "SCHED_FIFO priority 80 refused") == nullptr) {
        code |= 4;
      }
    }
    _exit(code);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "bit 1: no warning, 2: no error, 4: wrong message";
}

TEST(RtThread, PinsToACpu) {
  ThreadSpec spec;
  spec.cpu = 0;
  int cpu = -1;
  RtThread t(
      spec, [&] { cpu = sched_getcpu(); }, false);
  t.join();
  EXPECT_TRUE(t.report().pinned);
  EXPECT_EQ(cpu, 0);
}

}  // namespace
}  // namespace ddmr::rt
