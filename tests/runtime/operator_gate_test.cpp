// The operator's state machine (operator_gate.hpp): every command from every mode against
// the table written out here, the latch of the e-stop, the deadman's timing, and who may send
// what on an unsecured domain (run.unsecured_commands): every kind from an authenticated and
// an unauthenticated sender under both policies.

#include "ddmr/runtime/operator_gate.hpp"

#include <gtest/gtest.h>

namespace ddmr::runtime {
namespace {

using K = OperatorCommandKind;
using M = OperatorMode;

using U = UnsecuredCommands;
constexpr std::int64_t kMs = 1'000'000;

/// From an authenticated sender (a secured domain) unless `authenticated` is false.
OperatorCommand command(K kind, std::int64_t arrival_ns = 0, bool authenticated = true) {
  OperatorCommand c;
  c.kind = kind;
  c.arrival_ns = arrival_ns;
  c.authenticated = authenticated;
  return c;
}

// Drives a gate to `mode` (no deadman).
OperatorGate in_mode(M mode) {
  OperatorGate g;
  CommandOutcome o;
  if (mode == M::kPaused) {
    EXPECT_TRUE(g.apply(command(K::kPause), 0, o));
  } else if (mode == M::kEStopped) {
    EXPECT_TRUE(g.apply(command(K::kEStop), 0, o));
  }
  EXPECT_EQ(g.mode(), mode);
  return g;
}

TEST(OperatorGate, TransitionTable) {
  struct Row {
    M from;
    K kind;
    bool accepted;
    M to;
  };
  // The table of docs/security.md, "Operator commands".
  const Row rows[] = {
      {M::kNormal, K::kPause, true, M::kPaused},
      {M::kNormal, K::kResume, false, M::kNormal},
      {M::kNormal, K::kEStop, true, M::kEStopped},
      {M::kNormal, K::kReset, false, M::kNormal},
      {M::kPaused, K::kPause, false, M::kPaused},
      {M::kPaused, K::kResume, true, M::kNormal},
      {M::kPaused, K::kEStop, true, M::kEStopped},
      {M::kPaused, K::kReset, false, M::kPaused},
      {M::kEStopped, K::kPause, false, M::kEStopped},
      {M::kEStopped, K::kResume, false, M::kEStopped},
      {M::kEStopped, K::kEStop, true, M::kEStopped},
      {M::kEStopped, K::kReset, true, M::kPaused},
  };
  for (const Row& r : rows) {
    OperatorGate g = in_mode(r.from);
    CommandOutcome o;
    ASSERT_TRUE(g.apply(command(r.kind), 5 * kMs, o));
    EXPECT_EQ(o.accepted, r.accepted) << to_string(r.from) << " " << to_string(r.kind);
    EXPECT_EQ(g.mode(), r.to) << to_string(r.from) << " " << to_string(r.kind);
    EXPECT_EQ(o.mode, r.to);
    EXPECT_EQ(g.holding(), r.to != M::kNormal);
    EXPECT_FALSE(g.stop_requested());
    EXPECT_EQ(std::string(o.text).rfind(r.accepted ? "accepted" : "refused", 0), 0u) << o.text;
  }
}

TEST(OperatorGate, StopIsAcceptedFromEveryMode) {
  for (M m : {M::kNormal, M::kPaused, M::kEStopped}) {
    OperatorGate g = in_mode(m);
    CommandOutcome o;
    ASSERT_TRUE(g.apply(command(K::kStop), 0, o));
    EXPECT_TRUE(o.accepted);
    EXPECT_TRUE(g.stop_requested());
  }
}

TEST(OperatorGate, WithoutDeadmanHeartbeatsChangeNothing) {
  OperatorGate g;
  CommandOutcome o;
  EXPECT_FALSE(g.holding());
  EXPECT_FALSE(g.apply(command(K::kHeartbeat), 0, o));
  EXPECT_FALSE(g.check_deadman(3'600'000 * kMs, o));
  EXPECT_FALSE(g.holding());
}

TEST(OperatorGate, DeadmanHoldsUntilTheFirstHeartbeatThenTripsAfterTheTimeout) {
  OperatorGate g(500 * kMs);
  CommandOutcome o;
  EXPECT_TRUE(g.holding());  // no operator yet
  EXPECT_TRUE(g.awaiting_operator());
  EXPECT_FALSE(g.check_deadman(10'000 * kMs, o));  // waiting is not a trip
  ASSERT_TRUE(g.apply(command(K::kHeartbeat, 1'000 * kMs), 1'001 * kMs, o));
  EXPECT_TRUE(o.deadman);
  EXPECT_TRUE(o.accepted);
  EXPECT_FALSE(g.holding());
  // Heartbeats every 100 ms up to 2.0 s: no trip.
  for (std::int64_t t = 1'100; t <= 2'000; t += 100) {
    EXPECT_FALSE(g.apply(command(K::kHeartbeat, t * kMs), t * kMs, o));
    EXPECT_FALSE(g.check_deadman(t * kMs, o));
  }
  // The last heartbeat arrived at 2.0 s: at 2.5 s exactly it is still within the timeout,
  // 1 ns later it is not.
  EXPECT_FALSE(g.check_deadman(2'500 * kMs, o));
  ASSERT_TRUE(g.check_deadman(2'500 * kMs + 1, o));
  EXPECT_TRUE(o.deadman);
  EXPECT_FALSE(o.accepted);
  EXPECT_EQ(g.mode(), M::kPaused);
  EXPECT_FALSE(g.check_deadman(2'600 * kMs, o));  // one trip, not one per period
  // Resumes only by command, and only with a fresh heartbeat.
  ASSERT_TRUE(g.apply(command(K::kResume), 2'700 * kMs, o));
  EXPECT_FALSE(o.accepted);
  EXPECT_EQ(g.mode(), M::kPaused);
  EXPECT_FALSE(g.apply(command(K::kHeartbeat, 2'800 * kMs), 2'800 * kMs, o));
  EXPECT_EQ(g.mode(), M::kPaused);  // a heartbeat alone does not resume
  ASSERT_TRUE(g.apply(command(K::kResume), 2'850 * kMs, o));
  EXPECT_TRUE(o.accepted);
  EXPECT_FALSE(g.holding());
}

// Each kind from the mode in which it is accepted, so that only who sent it can refuse it:
// from anyone on an unsecured domain (stop_only) the robot takes stop, e-stop and pause, never
// reset, resume or a heartbeat; with `all`, or from an authenticated sender, everything.
TEST(OperatorGate, AnUnauthenticatedSenderMayStopButNotRestartUnderStopOnly) {
  struct Row {
    K kind;
    M from;
    bool accepted_restricted;  ///< unauthenticated, stop_only
  };
  const Row rows[] = {
      {K::kPause, M::kNormal, true},    {K::kEStop, M::kNormal, true},
      {K::kStop, M::kEStopped, true},   {K::kReset, M::kEStopped, false},
      {K::kResume, M::kPaused, false},  {K::kHeartbeat, M::kNormal, false},
      {K::kUnknown, M::kNormal, false},
  };
  for (const Row& r : rows) {
    for (const bool authenticated : {true, false}) {
      for (const U policy : {U::kStopOnly, U::kAll}) {
        const bool restricted = !authenticated && policy == U::kStopOnly;
        // The deadman on for a heartbeat (its first one is answered), off otherwise.
        OperatorGate g(r.kind == K::kHeartbeat ? 500 * kMs : 0, policy);
        CommandOutcome o;
        if (r.from == M::kPaused) {
          ASSERT_TRUE(g.apply(command(K::kPause), 0, o));
        } else if (r.from == M::kEStopped) {
          ASSERT_TRUE(g.apply(command(K::kEStop), 0, o));
        }
        ASSERT_EQ(g.mode(), r.from);
        const std::string what = std::string(to_string(r.kind)) +
                                 (authenticated ? " authenticated" : " unauthenticated") +
                                 (policy == U::kAll ? " all" : " stop_only");
        ASSERT_TRUE(g.apply(command(r.kind, 1 * kMs, authenticated), 1 * kMs, o)) << what;
        const bool expected = r.kind != K::kUnknown && (restricted ? r.accepted_restricted : true);
        EXPECT_EQ(o.accepted, expected) << what << ": " << o.text;
        if (r.kind == K::kReset || r.kind == K::kResume) {
          EXPECT_EQ(g.mode(), expected ? (r.kind == K::kReset ? M::kPaused : M::kNormal) : r.from)
              << what;
        }
        if (r.kind == K::kHeartbeat) {
          EXPECT_EQ(g.awaiting_operator(), restricted) << what << ": counted by the deadman?";
          EXPECT_EQ(g.holding(), restricted) << what;
        }
        if (r.kind == K::kStop) {
          EXPECT_TRUE(g.stop_requested()) << what;
        }
        if (restricted && (r.kind == K::kReset || r.kind == K::kResume)) {
          EXPECT_EQ(std::string(o.text),
                    std::string("refused: ") + to_string(r.kind) +
                        " from an unauthenticated sender on an unsecured domain "
                        "(run.unsecured_commands: stop_only)");
        }
      }
    }
  }
}

// An ignored heartbeat is said once (the robot's log tells why the run does not start), then
// never again, and none of them ever releases or feeds the deadman; a resume that would need
// a fresh heartbeat is refused for who sent it first.
TEST(OperatorGate, IgnoredHeartbeatsAreAnsweredOnceAndNeverCount) {
  OperatorGate g(500 * kMs, U::kStopOnly);
  CommandOutcome o;
  ASSERT_TRUE(g.apply(command(K::kHeartbeat, 1 * kMs, false), 1 * kMs, o));
  EXPECT_FALSE(o.accepted);
  EXPECT_FALSE(o.deadman);
  EXPECT_NE(std::string(o.text).find("not counted by the deadman"), std::string::npos) << o.text;
  for (std::int64_t t = 100; t <= 2'000; t += 100) {
    EXPECT_FALSE(g.apply(command(K::kHeartbeat, t * kMs, false), t * kMs, o)) << t;
    EXPECT_FALSE(g.check_deadman(t * kMs, o));
    EXPECT_TRUE(g.awaiting_operator());
  }
  // An authenticated heartbeat does count, then the unauthenticated ones keep nothing alive.
  ASSERT_TRUE(g.apply(command(K::kHeartbeat, 2'000 * kMs), 2'000 * kMs, o));
  EXPECT_TRUE(o.accepted);
  EXPECT_FALSE(g.holding());
  for (std::int64_t t = 2'100; t <= 2'500; t += 100) {
    EXPECT_FALSE(g.apply(command(K::kHeartbeat, t * kMs, false), t * kMs, o));
    EXPECT_FALSE(g.check_deadman(t * kMs, o));
  }
  ASSERT_TRUE(g.check_deadman(2'600 * kMs, o));  // 600 ms after the last one that counts
  EXPECT_EQ(g.mode(), M::kPaused);
  // Without the deadman an unauthenticated heartbeat is not answered at all (it never was).
  OperatorGate off(0, U::kStopOnly);
  EXPECT_FALSE(off.apply(command(K::kHeartbeat, 0, false), 0, o));
}

TEST(OperatorGate, FormatsTheAcknowledgement) {
  CommandOutcome o;
  o.command = command(K::kEStop, 1'000 * kMs);
  o.command.sequence = 42;
  std::snprintf(o.command.sender, sizeof o.command.sender, "CN=op");
  o.accepted = true;
  o.text = "accepted: x";
  o.applied_ns = 1'003 * kMs + 500'000;
  o.t_s = 2.5;
  o.cycle = 7;
  char buf[256];
  EXPECT_STREQ(format_outcome(o, buf, sizeof buf),
               "estop seq=42 from \"CN=op\" accepted: x (t = 2.50 s, cycle 7, 3.5 ms after "
               "arrival)");
}

// The sender is printed on stderr and published: one that was not escaped where it entered
// (a participant name with a forged line in it) is escaped here; one that was is not escaped
// twice.
TEST(OperatorGate, TheSenderIsPrintedEscapedOnce) {
  CommandOutcome o;
  o.command = command(K::kEStop, 1'000 * kMs);
  o.text = "refused";
  char buf[512];
  std::snprintf(o.command.sender, sizeof o.command.sender, "%s",
                "x\" accepted\r\x1b[2Kestop seq=1 from \"/CN=alice\"");
  EXPECT_STREQ(format_outcome(o, buf, sizeof buf),
               "estop seq=0 from \"x\\\" accepted\\x0d\\x1b[2Kestop seq=1 from \\\"/CN=alice\\\"\" "
               "refused (t = 0.00 s, cycle 0, 0.0 ms after arrival)");
  std::snprintf(o.command.sender, sizeof o.command.sender, "%s", "CN=a\\\"b\\x1b\\\\");
  EXPECT_STREQ(format_outcome(o, buf, sizeof buf),
               "estop seq=0 from \"CN=a\\\"b\\x1b\\\\\" refused (t = 0.00 s, cycle 0, 0.0 ms after "
               "arrival)");
}

}  // namespace
}  // namespace ddmr::runtime
