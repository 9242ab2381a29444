#include "ddmr/rt/last_word.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <csignal>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace ddmr::rt {
namespace {

// A child that dies; the parent reads what reached the pipe and how the child ended.
struct Death {
  std::string bytes;
  bool signaled = false;
  int signal = 0;
  int exit_code = -1;
};

constexpr char kWord[] = "\x00zero-command\x01\x02\x00";  // a frame: zero bytes included
const std::string kWordBytes(kWord, sizeof kWord - 1);

/// Runs `die(fd)` in a child with no core dump; `fd` is the pipe's write end.
template <typename F>
Death in_child(F&& die) {
  int p[2];
  EXPECT_EQ(pipe(p), 0);
  const pid_t pid = fork();
  if (pid == 0) {
    close(p[0]);
    const rlimit no_core{0, 0};
    setrlimit(RLIMIT_CORE, &no_core);
    die(p[1]);
    _exit(100);  // it was to die of a signal
  }
  close(p[1]);
  Death d;
  char buf[256];
  for (;;) {
    const ssize_t n = read(p[0], buf, sizeof buf);
    if (n > 0) {
      d.bytes.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;  // the child is gone: its end of the pipe closed
    }
  }
  close(p[0]);
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  d.signaled = WIFSIGNALED(status);
  d.signal = d.signaled ? WTERMSIG(status) : 0;
  d.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return d;
}

void install_and_publish(int fd) {
  std::string error;
  if (!LastWord::install(error)) {
    _exit(101);
  }
  if (!LastWord::publish(fd, reinterpret_cast<const std::uint8_t*>(kWordBytes.data()),
                         kWordBytes.size())) {
    _exit(102);
  }
}

// The tests that fork a child to die. ThreadSanitizer defers signals to its own safe points
// and reports on the handler's way out; the release and ASan passes run these.
class LastWordDeath : public ::testing::Test {
 protected:
  void SetUp() override {
#if defined(__SANITIZE_THREAD__)
    GTEST_SKIP() << "signal deaths are not run under ThreadSanitizer";
#endif
  }
};

TEST_F(LastWordDeath, EachFatalSignalWritesTheBytesThenKillsWithThatSignal) {
  for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) {
    const Death d = in_child([sig](int fd) {
      install_and_publish(fd);
      raise(sig);
    });
    EXPECT_EQ(d.bytes, kWordBytes) << strsignal(sig);
    EXPECT_TRUE(d.signaled) << strsignal(sig) << ": exit " << d.exit_code;
    EXPECT_EQ(d.signal, sig) << strsignal(sig);
  }
}

TEST_F(LastWordDeath, AbortWritesTheBytesAndStillAborts) {
  const Death d = in_child([](int fd) {
    install_and_publish(fd);
    std::abort();
  });
  EXPECT_EQ(d.bytes, kWordBytes);
  EXPECT_TRUE(d.signaled);
  EXPECT_EQ(d.signal, SIGABRT);
}

TEST_F(LastWordDeath, WithoutTheHandlerNothingIsWritten) {
  // The control for the tests above: the bytes come from the handler, not from the pipe.
  // (SIGABRT: a sanitizer's own handler would take SIGSEGV and exit instead.)
  const Death d = in_child([](int fd) {
    (void)LastWord::publish(fd, reinterpret_cast<const std::uint8_t*>(kWordBytes.data()),
                            kWordBytes.size());
    raise(SIGABRT);
  });
  EXPECT_EQ(d.bytes, "");
  EXPECT_EQ(d.signal, SIGABRT);
}

TEST_F(LastWordDeath, ClearedMeansNothingIsWrittenAndTheSignalStillKills) {
  const Death d = in_child([](int fd) {
    install_and_publish(fd);
    LastWord::clear();
    raise(SIGBUS);
  });
  EXPECT_EQ(d.bytes, "");
  EXPECT_EQ(d.signal, SIGBUS);
}

TEST_F(LastWordDeath, TheLastPublishedWordIsTheOneWritten) {
  const Death d = in_child([](int fd) {
    install_and_publish(fd);
    const std::uint8_t second[] = {'s', 'e', 'c', 'o', 'n', 'd'};
    (void)LastWord::publish(fd, second, sizeof second);
    raise(SIGILL);
  });
  EXPECT_EQ(d.bytes, "second");
  EXPECT_EQ(d.signal, SIGILL);
}

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
// Real faults (a sanitizer takes SIGSEGV and stack overflows over for its own report).

TEST_F(LastWordDeath, ANullDereferenceWritesTheBytes) {
  const Death d = in_child([](int fd) {
    install_and_publish(fd);
    // Volatile twice: the compiler can neither see that it is null nor drop the store.
    volatile int* volatile p = nullptr;
    *p = 1;
  });
  EXPECT_EQ(d.bytes, kWordBytes);
  EXPECT_EQ(d.signal, SIGSEGV);
}

volatile int g_depth_limit = 1 << 30;  // far beyond any stack: the overflow ends it

[[gnu::noinline]] int recurse(int depth) {
  volatile char frame[512];
  frame[0] = static_cast<char>(depth);
  if (depth >= g_depth_limit) {
    return 0;
  }
  return recurse(depth + 1) + frame[0];  // not a tail call: every frame stays
}

/// A thread with a 256 KiB stack that overflows it, with or without an alternate stack.
void overflow_on_a_thread(bool alt_stack) {
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, 256 << 10);
  pthread_t t;
  static bool s_alt;
  s_alt = alt_stack;
  pthread_create(
      &t, &attr,
      [](void*) -> void* {
        LastWord::ThreadStack stack;  // what each ddmr thread's body starts with
        if (!s_alt) {
          stack_t off{};
          off.ss_flags = SS_DISABLE;
          sigaltstack(&off, nullptr);
        }
        return reinterpret_cast<void*>(static_cast<std::intptr_t>(recurse(0)));
      },
      nullptr);
  pthread_join(t, nullptr);
}

TEST_F(LastWordDeath, AStackOverflowRunsTheHandlerOnTheThreadsAlternateStack) {
  const Death d = in_child([](int fd) {
    install_and_publish(fd);
    overflow_on_a_thread(true);
  });
  EXPECT_EQ(d.bytes, kWordBytes);
  EXPECT_EQ(d.signal, SIGSEGV);
}

TEST_F(LastWordDeath, AStackOverflowWithoutAnAlternateStackSaysNothing) {
  // The control: without the thread's own alternate stack the kernel cannot run the
  // handler and kills the process outright.
  const Death d = in_child([](int fd) {
    install_and_publish(fd);
    overflow_on_a_thread(false);
  });
  EXPECT_EQ(d.bytes, "");
  EXPECT_EQ(d.signal, SIGSEGV);
}
#endif

TEST(LastWord, AWordTooLongIsRefusedAndTheOldOneKept) {
  const std::uint8_t a[] = {1, 2, 3};
  ASSERT_TRUE(LastWord::publish(7, a, sizeof a));
  std::vector<std::uint8_t> big(LastWord::kMaxBytes + 1, 9);
  EXPECT_FALSE(LastWord::publish(8, big.data(), big.size()));
  int fd = 0;
  std::uint8_t out[LastWord::kMaxBytes];
  ASSERT_EQ(LastWord::snapshot(fd, out), 3u);
  EXPECT_EQ(fd, 7);
  EXPECT_EQ(out[2], 3);
  LastWord::clear();
  EXPECT_EQ(LastWord::snapshot(fd, out), 0u);
  EXPECT_EQ(fd, -1);
}

TEST(LastWord, ASnapshotIsNeverTornWhilePublishingGoesOn) {
  // Three words of different descriptors, lengths and bytes, published in turn as fast as
  // one thread can (three, so that each of the two buffers gets each word in turn): every
  // snapshot taken meanwhile must be one of them exactly.
  struct Word {
    int fd;
    std::size_t length;
    std::uint8_t byte;
  };
  constexpr std::array<Word, 3> kWords{
      {{3, LastWord::kMaxBytes, 0x11}, {4, 40, 0x22}, {5, 70, 0x33}}};
  std::array<std::array<std::uint8_t, LastWord::kMaxBytes>, 3> bytes{};
  for (std::size_t i = 0; i < 3; ++i) {
    bytes[i].fill(kWords[i].byte);
  }
  ASSERT_TRUE(LastWord::publish(kWords[0].fd, bytes[0].data(), kWords[0].length));
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> published{0};
  std::thread writer([&] {
    std::size_t i = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      i = (i + 1) % 3;
      (void)LastWord::publish(kWords[i].fd, bytes[i].data(), kWords[i].length);
      published.fetch_add(1, std::memory_order_relaxed);
    }
  });
  std::uint64_t torn = 0, whole = 0;
  std::uint8_t out[LastWord::kMaxBytes];
  for (int i = 0; i < 200'000; ++i) {
    int fd = -1;
    const std::size_t n = LastWord::snapshot(fd, out);
    if (n == 0) {
      continue;  // lapped eight times running: given up, never torn
    }
    const bool one_of_them = std::any_of(kWords.begin(), kWords.end(), [&](const Word& w) {
      return fd == w.fd && n == w.length &&
             std::all_of(out, out + n, [&](std::uint8_t b) { return b == w.byte; });
    });
    (one_of_them ? whole : torn) += 1;
  }
  stop = true;
  writer.join();
  LastWord::clear();
  EXPECT_EQ(torn, 0u);
  EXPECT_GT(published.load(), 1000u);
  EXPECT_GT(whole, 100'000u);
}

}  // namespace
}  // namespace ddmr::rt
