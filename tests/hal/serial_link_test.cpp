#include "ddmr/hal/serial_link.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "ddmr/protocol/messages.hpp"
#include "ddmr/rt/last_word.hpp"
#include "ddmr/rt/monotonic_clock.hpp"

namespace ddmr::hal {
namespace {

using namespace ddmr::protocol;

// The board's side on a pty master, scripted from the test.
class Board {
 public:
  static constexpr std::uint32_t kBootId = 0x00C0FFEE;
  Board() {
    master_ = posix_openpt(O_RDWR | O_NOCTTY);
    grantpt(master_);
    unlockpt(master_);
    path_ = ptsname(master_);
  }
  ~Board() { close(master_); }
  const std::string& path() const { return path_; }

  void send(std::uint8_t type, const std::uint8_t* payload, std::uint8_t n, std::uint16_t seq) {
    std::uint8_t wire[kMaxWireFrame];
    const std::size_t len = encode_frame(type, seq, payload, n, wire, sizeof wire);
    ASSERT_EQ(write(master_, wire, len), static_cast<ssize_t>(len));
  }
  void hello(std::uint8_t version) {
    HelloMsg h{version, 0, 1, 28000, kCapImu, 100, kBootId, 0x77, kResetExternal, 0};
    std::uint8_t p[kHelloBytes];
    seq_ = 0;  // every HELLO starts the board's sequence again
    send(kMsgHello, p, pack_hello(h, p), seq_++);
  }
  /// `taken`: the frame sequence of the last command taken (last_command_seq).
  void report(std::uint32_t t_us, std::int32_t left, std::int32_t right, std::uint16_t seq,
              std::uint16_t taken = 0) {
    SensorReportMsg r{t_us, left,          right, 1'000'000,
                      0,    kStatImuValid, taken, static_cast<std::uint16_t>(kBootId)};
    std::uint8_t p[kSensorReportBytes];
    send(kMsgSensorReport, p, pack_sensor_report(r, p), seq);
  }
  /// Reads what the host sent and answers a HELLO_REQUEST with HELLO of `version`.
  void answer_hello_requests(std::uint8_t version, std::atomic<bool>& stop) {
    FrameDecoder d;
    std::uint8_t buf[256];
    while (!stop) {
      const ssize_t n = read(master_, buf, sizeof buf);
      for (ssize_t i = 0; i < n; ++i) {
        if (d.feed(buf[i]) == kDecodeFrame && d.frame().type == kMsgHelloRequest) {
          hello(version);
          return;
        }
      }
    }
  }

  /// The next WHEEL_COMMAND the host wrote (blocks until one has come).
  WheelCommandMsg next_command() {
    FrameDecoder d;
    std::uint8_t b = 0;
    while (read(master_, &b, 1) == 1) {
      WheelCommandMsg m{};
      if (d.feed(b) == kDecodeFrame && d.frame().type == kMsgWheelCommand &&
          unpack_wheel_command(d.frame().payload, d.frame().length, &m)) {
        command_frame_sequence = d.frame().sequence;
        return m;
      }
    }
    ADD_FAILURE() << "the port closed before a command came";
    return {};
  }
  std::uint16_t command_frame_sequence = 0;  ///< of the last command next_command() read

 private:
  int master_ = -1;
  std::string path_;
  std::uint16_t seq_ = 0;
};

SerialLinkConfig config_for(const Board& b) {
  SerialLinkConfig c;
  c.device = b.path();
  c.hello_timeout_ns = 1'000'000'000;
  c.session.open_quiet_ns = 0;  // a pty has no bootloader to keep quiet for
  return c;
}

TEST(SerialLink, HandshakesThenDeliversReportsWithWrapsUndone) {
  Board board;
  SerialLink link(config_for(board));
  std::atomic<bool> stop{false};
  std::thread t([&] { board.answer_hello_requests(kProtocolVersion, stop); });
  std::string error;
  ASSERT_TRUE(link.open(error)) << error;
  t.join();
  // Counts cross the i32 wrap and the microsecond clock wraps: the host extends both.
  board.report(0xFFFFFF00u, INT32_MAX - 10, -5, 1);
  board.report(0x00000100u, INT32_MIN + 9, -6, 2);   // +20 counts, +512 us
  board.report(0x00000200u, INT32_MIN + 19, -7, 5);  // sequence 3 and 4 missing
  SensorFrame f1, f2, f3;
  ASSERT_TRUE(link.read_sensor(f1, 500'000'000));
  ASSERT_TRUE(link.read_sensor(f2, 500'000'000));
  ASSERT_TRUE(link.read_sensor(f3, 500'000'000));
  EXPECT_EQ(f2.left_counts - f1.left_counts, 20);
  EXPECT_EQ(f3.left_counts - f1.left_counts, 30);
  EXPECT_EQ(f2.right_counts - f1.right_counts, -1);
  EXPECT_EQ(f2.mcu_time_us - f1.mcu_time_us, 0x200u);
  EXPECT_NEAR(f1.imu_yaw_rad, 1.0, 1e-12);
  EXPECT_EQ(f1.odometry_epoch, 0u);
  EXPECT_EQ(link.status(f3.host_receive_ns).boot_id, Board::kBootId);
  EXPECT_EQ(link.status(f3.host_receive_ns).state, LinkState::kActive);
  EXPECT_EQ(link.counters().frames_ok, 3u);
  EXPECT_EQ(link.counters().sequence_gaps, 2u);
  // The link's health is judged from this, by the control thread (link_health_test.cpp).
  EXPECT_GE(f3.host_receive_ns, f2.host_receive_ns);
  EXPECT_GT(f1.host_receive_ns, 0);
}

// A report's age is judged on the board's clock: a backlog read after the host read nothing
// for 200 ms is as old as the board's clock says, though it arrives now.
TEST(SerialLink, ABacklogReadLateIsJudgedByTheBoardsClock) {
  Board board;
  SerialLink link(config_for(board));
  std::atomic<bool> stop{false};
  std::thread t([&] { board.answer_hello_requests(kProtocolVersion, stop); });
  std::string error;
  ASSERT_TRUE(link.open(error)) << error;
  t.join();
  constexpr std::uint32_t kT0Us = 5'000'000;
  board.report(kT0Us, 0, 0, 1);
  SensorFrame first;
  ASSERT_TRUE(link.read_sensor(first, 500'000'000));
  // The shortest a report takes on the line: 37 bytes at 10 bits each, at 115 200 baud.
  const std::int64_t wire_ns = 37LL * 10 * 1'000'000'000 / 115'200;  // 3.2 ms
  // The map's seed: the first report is placed where its bytes could first have landed, the
  // host's previous read (the handshake's), a little before its receipt.
  EXPECT_LE(first.board_sample_host_ns, first.host_receive_ns - wire_ns);
  const std::int64_t seed_early_ns = first.host_receive_ns - wire_ns - first.board_sample_host_ns;
  EXPECT_LT(seed_early_ns, 100'000'000);
  // The host reads nothing for 200 ms; the board sampled every 10 ms meanwhile.
  SensorFrame none;
  EXPECT_FALSE(link.read_sensor(none, 200'000'000));
  for (std::uint16_t i = 1; i <= 20; ++i) {
    board.report(kT0Us + 10'000u * i, 0, 0, static_cast<std::uint16_t>(1 + i));
  }
  SensorFrame oldest;
  ASSERT_TRUE(link.read_sensor(oldest, 500'000'000));
  const std::int64_t stalled_ns = oldest.host_receive_ns - first.host_receive_ns;
  ASSERT_GE(stalled_ns, 200'000'000);
  // Sampled 10 ms after the first report (itself placed seed_early_ns before one wire time
  // before its receipt): its age at receipt is the stall less those 10 ms, plus the wire time
  // and the seed's earliness, less what the drift bound lets the map rise over the stall (1.05 %).
  const std::int64_t age_ns = oldest.host_receive_ns - oldest.board_sample_host_ns;
  const auto rise_ns = static_cast<std::int64_t>(kMaxDriftRatio * static_cast<double>(stalled_ns));
  EXPECT_NEAR(static_cast<double>(age_ns),
              static_cast<double>(stalled_ns - 10'000'000 + wire_ns - rise_ns + seed_early_ns),
              1'000.0);
  EXPECT_GE(age_ns, 180'000'000);  // by its arrival it would be 0
}

// The host stalled right after the handshake (the same as across a reconnect or a board
// restart, when the clock map starts again): the new boot's backlog is read in one go. Its
// oldest report must be as old as the stall, not seeded as fresh at its receipt (issue 25).
TEST(SerialLink, TheFirstReportOfABacklogAfterTheHandshakeIsAsOldAsTheStall) {
  Board board;
  SerialLink link(config_for(board));
  std::atomic<bool> stop{false};
  std::thread t([&] { board.answer_hello_requests(kProtocolVersion, stop); });
  std::string error;
  ASSERT_TRUE(link.open(error)) << error;
  t.join();
  const std::int64_t opened_ns = rt::monotonic_ns();
  // The I/O thread does not read for 200 ms: the stall this test is about, not a wait for an
  // event. The board samples every 10 ms meanwhile.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  for (std::uint16_t i = 1; i <= 20; ++i) {
    board.report(5'000'000u + 10'000u * i, 0, 0, i);
  }
  SensorFrame oldest;
  ASSERT_TRUE(link.read_sensor(oldest, 500'000'000));
  const std::int64_t age_ns = oldest.host_receive_ns - oldest.board_sample_host_ns;
  EXPECT_GE(age_ns, oldest.host_receive_ns - opened_ns - 1'000'000);  // by its receipt: 3 ms
  EXPECT_GE(age_ns, 190'000'000);
}

// What a fatal signal's handler would write now, decoded: its frames and its descriptor.
std::vector<Frame> last_word_frames(int& fd) {
  std::uint8_t bytes[rt::LastWord::kMaxBytes];
  const std::size_t n = rt::LastWord::snapshot(fd, bytes);
  FrameDecoder d;
  std::vector<Frame> frames;
  for (std::size_t i = 0; i < n; ++i) {
    if (d.feed(bytes[i]) == kDecodeFrame) {
      frames.push_back(d.frame());
    }
  }
  return frames;
}

TEST(SerialLink, KeepsTheNextZeroCommandReadyAsTheLastWordUntilThePortCloses) {
  Board board;
  SerialLink link(config_for(board));
  std::atomic<bool> stop{false};
  std::thread t([&] { board.answer_hello_requests(kProtocolVersion, stop); });
  std::string error;
  ASSERT_TRUE(link.open(error)) << error;
  t.join();  // the link sent one HELLO_REQUEST: sequence 0
  int fd = -1;
  std::vector<Frame> frames = last_word_frames(fd);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_GE(fd, 0);
  EXPECT_EQ(frames[0].type, kMsgWheelCommand);
  EXPECT_EQ(frames[0].sequence, 1u);
  for (std::uint16_t seq = 1; seq <= 3; ++seq) {
    WheelCommand c;
    c.left_rad_s = 1.5;
    c.right_rad_s = -2.0;
    ASSERT_TRUE(link.write_command(c));
    frames = last_word_frames(fd);
    ASSERT_EQ(frames.size(), 1u);
    // The zero the board would take after the command just sent: the next sequence number.
    EXPECT_EQ(frames[0].sequence, seq + 1);
    WheelCommandMsg m{1, 1};
    ASSERT_TRUE(unpack_wheel_command(frames[0].payload, frames[0].length, &m));
    EXPECT_EQ(m.left_mrad_s, 0);
    EXPECT_EQ(m.right_mrad_s, 0);
  }
  link.close();
  frames = last_word_frames(fd);
  EXPECT_TRUE(frames.empty());
  EXPECT_EQ(fd, -1);
}

// A command written after its report turned run.link_degraded_s old (valid_until_ns) goes
// out as a zero command: held up on its way out, it is no fresher than its report.
TEST(SerialLink, ACommandPastItsReportsValidityGoesOutAsZero) {
  Board board;
  SerialLink link(config_for(board));
  std::atomic<bool> stop{false};
  std::thread t([&] { board.answer_hello_requests(kProtocolVersion, stop); });
  std::string error;
  ASSERT_TRUE(link.open(error)) << error;
  t.join();
  WheelCommand c;
  c.left_rad_s = 1.5;
  c.right_rad_s = -2.0;
  c.valid_until_ns = rt::monotonic_ns() + 10'000'000'000;  // valid for 10 s more
  ASSERT_TRUE(link.write_command(c));
  WheelCommandMsg m = board.next_command();
  EXPECT_EQ(m.left_mrad_s, 1500);
  EXPECT_EQ(m.right_mrad_s, -2000);
  c.valid_until_ns = rt::monotonic_ns() - 1;  // its report is already too old
  ASSERT_TRUE(link.write_command(c));
  m = board.next_command();
  EXPECT_EQ(m.left_mrad_s, 0);
  EXPECT_EQ(m.right_mrad_s, 0);
  EXPECT_EQ(link.counters().stale_commands_zeroed, 1u);
  c.valid_until_ns = 0;  // no limit
  ASSERT_TRUE(link.write_command(c));
  EXPECT_EQ(board.next_command().left_mrad_s, 1500);
}

// The board echoes a command's frame sequence (the host's frame counter); the link gives the
// host's own number of that command back, which the command latency is matched by.
TEST(SerialLink, AReportNamesTheCommandItsBoardTookByTheHostsNumber) {
  Board board;
  SerialLink link(config_for(board));
  std::atomic<bool> stop{false};
  std::thread t([&] { board.answer_hello_requests(kProtocolVersion, stop); });
  std::string error;
  ASSERT_TRUE(link.open(error)) << error;
  t.join();
  WheelCommand c;
  c.sequence = 41;
  ASSERT_TRUE(link.write_command(c));
  (void)board.next_command();
  const std::uint16_t first = board.command_frame_sequence;
  c.sequence = 42;
  ASSERT_TRUE(link.write_command(c));
  (void)board.next_command();
  const std::uint16_t second = board.command_frame_sequence;
  EXPECT_NE(first, second);
  board.report(1000, 0, 0, 1, first);
  board.report(2000, 0, 0, 2, second);
  board.report(3000, 0, 0, 3, static_cast<std::uint16_t>(second + 7));  // never sent
  SensorFrame f1, f2, f3;
  ASSERT_TRUE(link.read_sensor(f1, 500'000'000));
  ASSERT_TRUE(link.read_sensor(f2, 500'000'000));
  ASSERT_TRUE(link.read_sensor(f3, 500'000'000));
  EXPECT_EQ(f1.last_command_sequence, 41u);
  EXPECT_EQ(f2.last_command_sequence, 42u);
  EXPECT_EQ(f3.last_command_sequence, 0u);
}

TEST(SerialLink, RefusesAnotherProtocolVersion) {
  Board board;
  SerialLink link(config_for(board));
  std::atomic<bool> stop{false};
  std::thread t([&] { board.answer_hello_requests(9, stop); });
  std::string error;
  EXPECT_FALSE(link.open(error));
  t.join();
  EXPECT_NE(error.find("firmware speaks protocol 9, this host speaks 2"), std::string::npos)
      << error;
  // The port is closed again, and the link says refused, not "connecting": a board refused on
  // a reconnect during a run faults the run (the I/O thread reads this state).
  const LinkStatus st = link.status(0);
  EXPECT_EQ(st.state, LinkState::kRefused);
  EXPECT_NE(std::string(st.last_error).find("firmware speaks protocol 9"), std::string::npos)
      << st.last_error;
}

TEST(SerialLink, NoHelloTimesOutWithAClearError) {
  Board board;
  SerialLinkConfig c = config_for(board);
  c.hello_timeout_ns = 300'000'000;
  SerialLink link(c);
  std::string error;
  EXPECT_FALSE(link.open(error));
  EXPECT_NE(error.find("no HELLO from the board within 300 ms"), std::string::npos) << error;
}

TEST(SerialLink, MissingDeviceIsAClearError) {
  SerialLinkConfig c;
  c.device = "/nonexistent/ttyACM9";
  SerialLink link(c);
  std::string error;
  EXPECT_FALSE(link.open(error));
  EXPECT_EQ(error, "/nonexistent/ttyACM9: No such file or directory");
}

// The status's texts are printed on the status line and in the run's report and published
// as events, as they are: a device path from the config with a terminal's control bytes in
// it is there escaped by the one rule (ddmr/text), never as the bytes themselves.
TEST(SerialLink, StatusTextsAreEscaped) {
  SerialLinkConfig c;
  c.device = "/nonexistent/tty\x1b]0;x\a\x1b[2K\r\"ACM9";
  SerialLink link(c);
  std::string error;
  EXPECT_FALSE(link.open(error));
  const LinkStatus st = link.status(0);
  EXPECT_STREQ(st.last_error,
               "/nonexistent/tty\\x1b]0;x\\x07\\x1b[2K\\x0d\\\"ACM9: No such file or directory");
}

}  // namespace
}  // namespace ddmr::hal
