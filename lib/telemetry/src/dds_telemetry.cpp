#include "ddmr/telemetry/dds_telemetry.hpp"

#include <time.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <optional>
#include <string_view>
#include <thread>

#include "ddmr/telemetry/command_reader.hpp"
#include "ddmr/telemetry/dds_participant.hpp"
#include "ddmr/telemetry/dds_topic.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetry.h"
#include "ddmr/telemetry/receive_boundary.hpp"
#include "ddmr/telemetry/robot_partition.hpp"
#include "ddmr/telemetry/ros2_messages.hpp"
#include "ddmr/telemetry/ros2_namespace.hpp"
#include "ddmr/telemetry/telemetry_messages.hpp"
#include "ddmr/telemetry/topic_qos.hpp"
#include "ddmr/telemetry/wire_enums.hpp"

namespace ddmr::telemetry {

using namespace eprosima::fastdds::dds;

std::uint64_t wall_clock_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000u +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

namespace {

// The prefix of the event a robot publishes during its start-up look for a duplicate id: two
// robots that start at the same moment see each other's claim before either publishes a state.
constexpr std::string_view kClaimPrefix = "start-up: claiming robot id ";
// The event a robot publishes as its look ends with the id kept: any event but a claim tells a
// robot still looking that the id is taken, before the first state is published.
constexpr std::string_view kKeepPrefix = "start-up: keeping robot id ";

void report_to_stderr(const std::string& line) {
  std::fprintf(stderr, "ddmr run: DDS: %s\n", line.c_str());
}

using GuidPrefix = eprosima::fastrtps::rtps::GuidPrefix_t;

// A reader for the duplicate-id look on `writer`'s own topic (a topic exists once per
// participant); throws DdsError when it cannot be created.
DataReader* look_reader(Subscriber& sub, DataWriter& writer, TopicId id) {
  DataReader* r = sub.create_datareader(writer.get_topic(), reader_qos(topic(id).qos));
  if (r == nullptr) {
    throw DdsError(std::string("cannot create a DDS reader for ") + topic(id).name);
  }
  return r;
}

/// What the duplicate-id look has seen of other robots with this id.
struct IdLook {
  bool running = false;              ///< a robot that runs with it (its states, its events)
  std::optional<GuidPrefix> keeper;  ///< the first one whose look ended keeping it
  std::int64_t keeper_stamp_ns = 0;  ///< its keeping event's source timestamp (wall clock)
  std::optional<GuidPrefix> rival;   ///< the lowest one claiming it at the same moment
  /// Another robot is past its look with the id: running, or at the end of its look.
  [[nodiscard]] bool taken() const { return running || keeper.has_value(); }
};

void note_lowest(std::optional<GuidPrefix>& lowest, const GuidPrefix& g) {
  if (!lowest || g < *lowest) {
    lowest = g;
  }
}

// Takes every sample waiting on the look's readers (states first; none more once `running`):
// another participant's state or an event that is not of a look means it runs with the id;
// its claim makes it a rival, its keeping event a keeper.
void take_look_samples(ReceiveBoundary& boundary, DataReader* states, DataReader* events,
                       const GuidPrefix& own, const std::string& id, IdLook& look) {
  auto other = [&](const std::string& robot, const SampleInfo& info) {
    return robot == id && info.sample_identity.writer_guid().guidPrefix != own;
  };
  RobotState s;
  Event e;
  SampleInfo info;
  while (!look.running && boundary.take(states, s, info)) {
    look.running = other(s.robot_id(), info);
  }
  while (!look.running && boundary.take(events, e, info)) {
    if (!other(e.robot_id(), info)) {
      continue;
    }
    const GuidPrefix& writer = info.sample_identity.writer_guid().guidPrefix;
    const bool start = e.kind() == EVENT_KIND_START;
    if (start && e.text().rfind(kClaimPrefix, 0) == 0) {
      note_lowest(look.rival, writer);
    } else if (start && e.text().rfind(kKeepPrefix, 0) == 0) {
      // The first to say so: the earliest source timestamp, then the lower GUID.
      const std::int64_t stamp = info.source_timestamp.to_ns();
      if (!look.keeper || stamp < look.keeper_stamp_ns ||
          (stamp == look.keeper_stamp_ns && writer < *look.keeper)) {
        look.keeper = writer;
        look.keeper_stamp_ns = stamp;
      }
    } else {
      look.running = true;
    }
  }
}

// The writers matched by the look's readers, in all.
int matched_by(DataReader* states, DataReader* events) {
  int matched = 0;
  for (DataReader* r : {states, events}) {
    SubscriptionMatchedStatus m;
    r->get_subscription_matched_status(m);
    matched += m.total_count;
  }
  return matched;
}

/// When the look may end: `settle` without a new match or a new participant, or `max_wait`
/// in all. Quiet means no new match and no new participant: on a loaded host another robot's
/// participant can be discovered well before its writers match the readers, and the look
/// must not end in between.
class LookSettling {
 public:
  using Clock = std::chrono::steady_clock;
  LookSettling(int settle_ms, int max_wait_ms)
      : settle_(settle_ms), max_wait_(max_wait_ms), start_(Clock::now()), last_change_(start_) {}

  // Notes the counts now; true when the look is over.
  bool over(int now_matched, std::size_t now_peers) {
    const auto now = Clock::now();
    if (now_matched != matched_ || now_peers != peers_) {
      matched_ = now_matched;
      peers_ = now_peers;
      last_change_ = now;
    }
    return now - last_change_ > settle_ || now - start_ > max_wait_;
  }

 private:
  std::chrono::milliseconds settle_;
  std::chrono::milliseconds max_wait_;
  Clock::time_point start_;
  Clock::time_point last_change_;
  int matched_ = 0;
  std::size_t peers_ = 0;
};

// Two robots claimed the id at the same moment: the lower GUID prefix keeps it, and both say
// so on stderr, each naming the other (`who`). True when this robot (`own`) lost.
bool lost_to_rival(const std::string& id, const GuidPrefix& own, const GuidPrefix& rival,
                   const std::string& who) {
  const bool lost = rival < own;
  report_to_stderr("robot id '" + id + "' was claimed at the same moment by " + who +
                   (lost ? ", whose GUID is lower: it keeps the id and this robot refuses"
                         : ", whose GUID is higher: this robot keeps the id and that one "
                           "refuses"));
  return lost;
}

// Two robots ended their looks with the id at the same moment, neither having seen the
// other's claim in time (a loaded host): each has published its keeping event and sees the
// other's; the lower GUID prefix keeps the id. True when this robot (`own`) lost.
bool lost_to_keeper(const std::string& id, const GuidPrefix& own, std::int64_t own_stamp_ns,
                    const IdLook& look, const std::string& who) {
  // Both robots compare the same two stamps (each its own and the other's, both as written),
  // so they agree whatever their clocks' offset; a robot that kept it first may already run
  // without having seen this one's keeping (its window ended before it arrived).
  const std::int64_t first_by_ns = own_stamp_ns - look.keeper_stamp_ns;
  const bool lost = first_by_ns > 0 || (first_by_ns == 0 && *look.keeper < own);
  char gap[64];
  std::snprintf(gap, sizeof gap, "%.1f ms %s", std::abs(static_cast<double>(first_by_ns)) * 1e-6,
                first_by_ns > 0 ? "before" : "after");
  report_to_stderr("robot id '" + id + "' was kept " + gap + " this robot by " + who +
                   (lost ? ", which kept it first: it keeps the id and this robot refuses"
                         : ", which kept it later: this robot keeps the id and that one "
                           "refuses"));
  return lost;
}

// What the look sees within `confirm_ms` after this robot said it keeps the id: every sample
// of the window (a keeping event can arrive before the states of a robot that already runs,
// and one that runs must win), unless one shows a robot that runs.
IdLook confirm_look(ReceiveBoundary& boundary, DataReader* states, DataReader* events,
                    const GuidPrefix& own, const std::string& id, int confirm_ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(confirm_ms);
  IdLook look;
  while (!look.running && std::chrono::steady_clock::now() < end) {
    take_look_samples(boundary, states, events, own, id, look);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return look;
}

}  // namespace

struct DdsTelemetry::Impl {
  DdsConfig config;
  // Before the participant: they outlive the participant's callbacks.
  PeerIdentities peers;
  ReceiveBoundary boundary{&peers, report_to_stderr};
  std::optional<CommandReader> command_listener;
  DdsParticipant participant;
  Publisher* publisher = nullptr;
  /// By TopicId; null for a topic not published (the ROS 2 ones without ros2_compat).
  std::array<DataWriter*, kTopicCount> writers{};
  std::atomic<std::uint32_t> event_number{0};  // the look may run beside the telemetry thread
  ddmr::telemetry::RobotState state_msg;
  const std::string odom_frame;  ///< the ROS 2 frames, in the robot's namespace
  const std::string base_frame;

  Impl(const DdsConfig& c, rt::SpscQueue<runtime::OperatorCommand>* commands)
      : config(c),
        peers(c.secured()),
        participant(c, "ddmr/" + c.robot_id, &peers),
        odom_frame(ros2_frame(c.robot_id, "odom")),
        base_frame(ros2_frame(c.robot_id, "base_link")) {
    if (const std::string why = ros2_names_problem(c.robot_id); c.ros2_compat && !why.empty()) {
      throw DdsError("telemetry.ros2_compat: " + why);
    }
    DomainParticipant* p = participant.get();
    boundary.set_own_participant(p->guid().guidPrefix);
    // ddmr's topics in this robot's partition (robot_partition.hpp); ROS 2's in the default.
    publisher = p->create_publisher(publisher_qos(robot_partition(c.robot_id)));
    Publisher* ros2_publisher = c.ros2_compat ? p->create_publisher(publisher_qos("")) : nullptr;
    if (publisher == nullptr || (c.ros2_compat && ros2_publisher == nullptr)) {
      throw DdsError("cannot create a DDS publisher");
    }
    try {
      for (const TopicSpec& t : kTopics) {
        if (t.family == TopicFamily::kDdmr) {
          writers[static_cast<std::size_t>(t.id)] = create_writer(*p, *publisher, t.id);
        } else if (t.family == TopicFamily::kRos2 && c.ros2_compat) {
          writers[static_cast<std::size_t>(t.id)] =
              create_writer(*p, *ros2_publisher, t.id, topic_name(t, c.robot_id));
        }
      }
    } catch (const DdsError& e) {
      if (!c.secured()) {
        throw;
      }
      // Access control: the enclave's permissions are for another robot id (or role).
      throw DdsSecurityError(std::string(e.what()) + " in partition " +
                             robot_partition(c.robot_id) +
                             ": access control refused it to enclave '" + c.enclave +
                             "' (its permissions are for another robot id or role: ddmr keys "
                             "enclave NAME --role robot --robot-id " +
                             c.robot_id + ")");
    }
    state_msg.robot_id(c.robot_id);
    if (commands != nullptr) {
      command_listener.emplace(c.robot_id, peers, boundary, *commands, c.secured());
      Subscriber* subscriber = p->create_subscriber(subscriber_qos(robot_partition(c.robot_id)));
      if (subscriber == nullptr) {
        throw DdsError("cannot create a DDS subscriber");
      }
      DataReader* reader = create_reader(*p, *subscriber, TopicId::kCommands);
      if (reader->set_listener(&*command_listener, StatusMask::data_available()) !=
          ReturnCode_t::RETCODE_OK) {
        throw DdsError("cannot listen to the operator commands");
      }
    }
  }

  [[nodiscard]] DataWriter* writer(TopicId id) const {
    return writers[static_cast<std::size_t>(id)];
  }
};

DdsTelemetry::DdsTelemetry(const DdsConfig& config,
                           rt::SpscQueue<runtime::OperatorCommand>* commands)
    : impl_(std::make_unique<Impl>(config, commands)) {}

bool DdsTelemetry::robot_id_taken(int settle_ms, int max_wait_ms) {
  DomainParticipant* p = impl_->participant.get();
  // Only this id's partition: a robot with another id is none of this look's business.
  Subscriber* sub = p->create_subscriber(subscriber_qos(robot_partition(impl_->config.robot_id)));
  if (sub == nullptr) {
    throw DdsError("cannot create a DDS subscriber");
  }
  DataReader* states =
      look_reader(*sub, *impl_->writer(TopicId::kRobotState), TopicId::kRobotState);
  DataReader* events = look_reader(*sub, *impl_->writer(TopicId::kEvents), TopicId::kEvents);
  const auto own = p->guid().guidPrefix;
  const std::string& id = impl_->config.robot_id;
  // This robot's claim, for a robot that starts at the same moment (it publishes no state
  // before its own look ends either).
  on_event(runtime::EventKind::kStart,
           std::string(kClaimPrefix) + id + " (looking for a robot with the same id)");
  LookSettling settling(settle_ms, max_wait_ms);
  IdLook look;
  while (!look.taken()) {
    take_look_samples(impl_->boundary, states, events, own, id, look);
    if (settling.over(matched_by(states, events), impl_->peers.discovered())) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  bool taken = look.taken() ||
               (look.rival && lost_to_rival(id, own, *look.rival, impl_->peers.of(*look.rival)));
  if (!taken) {
    // A robot whose look ended at the same moment may not have seen this one's claim, nor
    // this one its claim: both would run. So this robot says at once that it keeps the id (a
    // robot still looking then refuses), and listens for half the settling time more: a robot
    // seen running then keeps the id; of two that said the same, the one that said it first.
    const auto own_stamp_ns = static_cast<std::int64_t>(wall_clock_ns());
    on_event(runtime::EventKind::kStart, std::string(kKeepPrefix) + id);
    const IdLook after =
        confirm_look(impl_->boundary, states, events, own, id, std::max(settle_ms / 2, 100));
    taken = after.running || (after.keeper && lost_to_keeper(id, own, own_stamp_ns, after,
                                                             impl_->peers.of(*after.keeper)));
  }
  sub->delete_contained_entities();
  p->delete_subscriber(sub);
  return taken;
}

DdsTelemetry::~DdsTelemetry() {
  // The last events (the run's end, the acknowledgement of a stop) reach the readers that
  // matched before the participant goes: bounded, so that a stalled reader cannot hold the
  // exit.
  if (DataWriter* w = impl_->writer(TopicId::kEvents); w != nullptr) {
    (void)w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  }
}

// Every publishing call below runs inside `guard`: whatever Fast DDS or the generated code
// throws is a dropped sample, never an exception into the telemetry thread.
template <typename Body>
void DdsTelemetry::guard(Body&& body) noexcept {
  try {
    body();
  } catch (...) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
  }
}

void DdsTelemetry::on_state(const runtime::StateSample& s, double progress) {
  guard([&] { write_state(s, progress); });
}

void DdsTelemetry::write_state(const runtime::StateSample& s, double progress) {
  RobotState& m = impl_->state_msg;
  const std::uint64_t stamp = wall_clock_ns();
  fill_robot_state(s, progress, stamp, m);
  auto count = [this](bool ok) {
    (ok ? written_ : dropped_).fetch_add(1, std::memory_order_relaxed);
  };
  count(impl_->writer(TopicId::kRobotState)->write(&m));
  if (DataWriter* w = impl_->writer(TopicId::kRos2Odometry); w != nullptr) {
    auto odom = to_odometry(s, stamp, impl_->odom_frame, impl_->base_frame);
    count(w->write(&odom));
  }
  if (DataWriter* w = impl_->writer(TopicId::kRos2ReferencePose); w != nullptr) {
    auto ref = to_reference_pose(s, stamp, impl_->odom_frame);
    count(w->write(&ref));
  }
}

void DdsTelemetry::on_loop_stats(const runtime::LoopReport& r) {
  guard([&] { write_loop_stats(r); });
}

void DdsTelemetry::write_loop_stats(const runtime::LoopReport& r) {
  LoopStats m;
  fill_loop_stats(r, wall_clock_ns(), dropped(), impl_->boundary.rejected(), m);
  m.robot_id(impl_->config.robot_id);
  (impl_->writer(TopicId::kLoopStats)->write(&m) ? written_ : dropped_)
      .fetch_add(1, std::memory_order_relaxed);
}

void DdsTelemetry::on_event(runtime::EventKind kind, const std::string& text) {
  guard([&] { write_event(kind, text, nullptr); });
}

void DdsTelemetry::on_command_outcome(const runtime::CommandOutcome& o, runtime::EventKind kind,
                                      const std::string& text) {
  guard([&] { write_event(kind, text, &o); });
}

std::uint64_t DdsTelemetry::rejected() const noexcept {
  return impl_->boundary.rejected();
}

void DdsTelemetry::write_event(runtime::EventKind kind, const std::string& text,
                               const runtime::CommandOutcome* answered) {
  Event m;
  fill_event(kind, text, answered, wall_clock_ns(), ++impl_->event_number, m);
  m.robot_id(impl_->config.robot_id);
  (impl_->writer(TopicId::kEvents)->write(&m) ? written_ : dropped_)
      .fetch_add(1, std::memory_order_relaxed);
}

}  // namespace ddmr::telemetry
