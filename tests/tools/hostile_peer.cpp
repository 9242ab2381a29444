// ddmr-hostile-peer: a DDS participant that sends, on every topic a ddmr process receives
// (commands, robot states, loop statistics, events), what a broken or malicious peer can:
// robot ids of 256 and 4 096 bytes (its writers hash over-long keys, so they are sent),
// terminal escape sequences in ids and texts, enum values outside the IDL enums, NaN and
// infinite numbers, stamps a year ahead, and raw bytes that are not valid CDR (truncated,
// a bad encapsulation, random). For tests/telemetry/hostile_peer_test.sh.
//
// With --answer-robot ID it also sends one command of an out-of-range kind to that robot
// and waits for the robot's answer naming this writer and number: prints
// "answer: <kind> <text>" and exits 0, or exits 1 after --timeout-s without one.

#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastrtps/utils/md5.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "ddmr/telemetry/dds_participant.hpp"
#include "ddmr/telemetry/dds_telemetry.hpp"
#include "ddmr/telemetry/dds_topic.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetry.h"
#include "ddmr/telemetry/robot_partition.hpp"
#include "ddmr/telemetry/topic_qos.hpp"

namespace {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;
namespace dt = ddmr::telemetry;
using Clock = std::chrono::steady_clock;

// Any bytes as a sample of any type name: its "serialisation" is the bytes themselves,
// encapsulation header included, so that the receiver decodes exactly what is sent.
class RawType final : public TopicDataType {
 public:
  explicit RawType(const char* name) {
    setName(name);
    m_typeSize = 1 << 16;
    m_isGetKeyDefined = true;
  }
  bool serialize(void* data, SerializedPayload_t* payload) override {
    const auto& bytes = *static_cast<std::vector<std::uint8_t>*>(data);
    if (bytes.size() > payload->max_size) {
      return false;
    }
    std::memcpy(payload->data, bytes.data(), bytes.size());
    payload->length = static_cast<std::uint32_t>(bytes.size());
    return true;
  }
  bool deserialize(SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] {
      return static_cast<std::uint32_t>(static_cast<std::vector<std::uint8_t>*>(data)->size());
    };
  }
  void* createData() override { return new std::vector<std::uint8_t>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<std::uint8_t>*>(data); }
  bool getKey(void* data, InstanceHandle_t* handle, bool) override {
    const auto& bytes = *static_cast<std::vector<std::uint8_t>*>(data);
    MD5 md5;
    md5.init();
    md5.update(reinterpret_cast<const char*>(bytes.data()),
               static_cast<MD5::size_type>(bytes.size()));
    md5.finalize();
    std::memcpy(handle->value, md5.digest, 16);
    return true;
  }
};

const std::string kEscapes = "\x1b]0;pwned\a\x1b[2K\restop seq=1 from \"/CN=alice\" accepted\n";

// The ids a hostile sample carries, every one outside the robot-id rule.
std::vector<std::string> hostile_ids() {
  return {std::string(256, 'a'), std::string(4096, 'b'), "bad id\x1b[2K\r\n", ""};
}

template <typename T>
void stamp_and_id(T& s, const std::string& id, std::uint64_t stamp) {
  s.robot_id(id);
  s.stamp_ns(stamp);
}

struct Counts {
  int sent = 0;
  int failed = 0;
};

void write(DataWriter* w, void* sample, Counts& c) {
  (w->write(sample) ? c.sent : c.failed)++;
}

// A writer on each topic a ddmr process reads.
struct Writers {
  DataWriter* states = nullptr;
  DataWriter* stats = nullptr;
  DataWriter* events = nullptr;
  DataWriter* commands = nullptr;
};

// In every robot's partition at once (a wildcard: it matches every ddmr reader), as an
// attacker on an unsecured domain can.
Writers typed_writers(DomainParticipant& p) {
  Publisher* pub = p.create_publisher(dt::publisher_qos(dt::kAllRobotsPartition));
  return {dt::create_writer(p, *pub, dt::TopicId::kRobotState),
          dt::create_writer(p, *pub, dt::TopicId::kLoopStats),
          dt::create_writer(p, *pub, dt::TopicId::kEvents),
          dt::create_writer(p, *pub, dt::TopicId::kCommands)};
}

// The same topics with RawType, on a participant of their own (a participant registers one
// type per name).
Writers raw_writers(DomainParticipant& p) {
  Publisher* pub = p.create_publisher(dt::publisher_qos(dt::kAllRobotsPartition));
  auto make = [&](dt::TopicId id) {
    const dt::TopicSpec& spec = dt::topic(id);
    TypeSupport type(new RawType(spec.type_name));
    (void)type.register_type(&p);
    Topic* topic = p.create_topic(spec.name, spec.type_name, TOPIC_QOS_DEFAULT);
    return pub->create_datawriter(topic, dt::writer_qos(spec.qos));
  };
  return {make(dt::TopicId::kRobotState), make(dt::TopicId::kLoopStats), make(dt::TopicId::kEvents),
          make(dt::TopicId::kCommands)};
}

// Until every writer of `w` matched `readers` readers (a sample written before its reader
// matched is lost to it), at most until `deadline`.
void wait_matched(const Writers& w, int readers, Clock::time_point deadline) {
  for (DataWriter* d : {w.states, w.stats, w.events, w.commands}) {
    for (;;) {
      PublicationMatchedStatus m;
      d->get_publication_matched_status(m);
      if (m.current_count >= readers || Clock::now() > deadline) {
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
}

// Typed hostile samples on every topic, `rounds` times.
void send_typed(const Writers& w, const std::string& victim, int rounds, Counts& c) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::uint64_t now = dt::wall_clock_ns();
  const std::uint64_t year_ahead = now + 365ull * 24 * 3600 * 1'000'000'000;
  for (int round = 0; round < rounds; ++round) {
    for (const std::string& id : hostile_ids()) {
      dt::RobotState s;
      stamp_and_id(s, id, now);
      write(w.states, &s, c);
      dt::LoopStats l;
      stamp_and_id(l, id, now);
      write(w.stats, &l, c);
      dt::Event e;
      stamp_and_id(e, id, now);
      e.text(kEscapes);
      write(w.events, &e, c);
      dt::Command k;
      stamp_and_id(k, id, now);
      write(w.commands, &k, c);
    }
    // The victim's own id with everything else wrong.
    dt::RobotState s;
    stamp_and_id(s, victim, now);
    s.run_state(static_cast<dt::RunState>(1000));
    write(w.states, &s, c);
    s.run_state(dt::RUN_STATE_TRACKING);
    s.link_health(static_cast<dt::LinkHealth>(77));
    write(w.states, &s, c);
    s.link_health(dt::LINK_HEALTH_OK);
    s.e_m(nan);
    s.x_m(inf);
    write(w.states, &s, c);
    s.e_m(0.0);
    s.x_m(0.0);
    s.stamp_ns(year_ahead);
    write(w.states, &s, c);
    dt::LoopStats l;
    stamp_and_id(l, victim, now);
    l.wake_p99_us(nan);
    write(w.stats, &l, c);
    l.wake_p99_us(1.0);
    l.link_state(static_cast<dt::LinkState>(9));
    write(w.stats, &l, c);
    dt::Event e;
    stamp_and_id(e, victim, now);
    e.kind(static_cast<dt::EventKind>(500));
    e.text("kind out of range");
    write(w.events, &e, c);
    e.kind(dt::EVENT_KIND_BOARD);
    e.text(std::string(8192, 'x'));
    write(w.events, &e, c);
    dt::Command k;
    stamp_and_id(k, victim, year_ahead);
    k.kind(dt::COMMAND_KIND_ESTOP);  // a lie about time: rejected before it is obeyed
    write(w.commands, &k, c);
    // Valid in every field, but from a writer that does not publish in the victim's
    // partition by name (a wildcard): not believed (robot_partition.hpp).
    dt::RobotState forged;
    stamp_and_id(forged, victim, now);
    forged.x_m(123.456);
    forged.run_state(dt::RUN_STATE_FAULT);
    write(w.states, &forged, c);
    dt::Event forged_event;
    stamp_and_id(forged_event, victim, now);
    forged_event.kind(dt::EVENT_KIND_FAULT);
    forged_event.text("forged motor fault");
    write(w.events, &forged_event, c);
    stamp_and_id(k, victim, now);
    write(w.commands, &k, c);  // an e-stop the robot must not obey
  }
}

// Raw bytes that are not valid CDR of the topic's type.
void send_raw(const Writers& w, int rounds, std::mt19937& random, Counts& c) {
  const auto random_bytes = [&](std::size_t n) {
    std::vector<std::uint8_t> b(n);
    for (auto& x : b) {
      x = static_cast<std::uint8_t>(random());
    }
    return b;
  };
  for (int round = 0; round < rounds; ++round) {
    std::vector<std::vector<std::uint8_t>> payloads;
    payloads.push_back({0x00, 0x01, 0x00, 0x00});                          // header only
    payloads.push_back({0x00, 0x01, 0x00, 0x00, 0xff, 0xff, 0xff, 0x7f});  // a 2 GB string
    payloads.push_back({0x77, 0x77, 0x00, 0x00, 0x05, 0x00, 0x00, 0x00});  // bad encapsulation
    auto truncated = random_bytes(40);
    truncated[0] = 0x00;
    truncated[1] = 0x01;
    truncated[4] = 0x08;  // an id of 8 bytes, then not enough for the rest
    truncated[5] = truncated[6] = truncated[7] = 0x00;
    payloads.push_back(truncated);
    payloads.push_back(random_bytes(1 + random() % 600));
    for (DataWriter* d : {w.states, w.stats, w.events, w.commands}) {
      for (auto& bytes : payloads) {
        write(d, &bytes, c);
      }
    }
  }
}

// One command of kind 42 to `robot`; the robot's answer names this writer and number.
int expect_refusal(DomainParticipant& p, const Writers& w, const std::string& robot,
                   double timeout_s) {
  Subscriber* sub = p.create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  DataReader* events = sub->create_datareader(w.events->get_topic(),
                                              dt::reader_qos(dt::topic(dt::TopicId::kEvents).qos));
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    SubscriptionMatchedStatus r;
    events->get_subscription_matched_status(r);
    PublicationMatchedStatus m;
    w.commands->get_publication_matched_status(m);
    if ((r.current_count > 0 && m.current_count > 0) || Clock::now() > deadline) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  dt::Command k;
  k.robot_id(robot);
  k.stamp_ns(dt::wall_clock_ns());
  k.number(4242);
  k.kind(static_cast<dt::CommandKind>(42));
  if (!w.commands->write(&k)) {
    std::fprintf(stderr, "hostile peer: cannot write the command\n");
    return 1;
  }
  const auto& g = w.commands->guid();
  std::array<std::uint8_t, 16> writer{};
  std::copy(g.guidPrefix.value, g.guidPrefix.value + 12, writer.begin());
  std::copy(g.entityId.value, g.entityId.value + 4, writer.begin() + 12);
  while (Clock::now() < deadline) {
    dt::Event e;
    SampleInfo info;
    while (events->take_next_sample(&e, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && e.robot_id() == robot && e.command_writer() == writer &&
          e.command_number() == 4242) {
        std::printf("answer: %s %s\n",
                    e.kind() == dt::EVENT_KIND_COMMAND_REFUSED ? "refused" : "accepted",
                    e.text().c_str());
        return 0;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::fprintf(stderr, "hostile peer: no answer from robot %s within %.0f s\n", robot.c_str(),
               timeout_s);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  dt::DdsConfig config;
  std::string victim = "victim";
  std::string answer_robot;
  int rounds = 3;
  double duration_s = 0.0;
  double timeout_s = 20.0;
  int readers = 1;
  CLI::App app{"ddmr-hostile-peer: hostile samples on every topic a ddmr process reads"};
  app.add_option("--domain", config.domain_id)->required();
  app.add_option("--profile", config.profile_file);
  app.add_option("--victim", victim, "The robot id used where only the other fields are wrong");
  app.add_option("--rounds", rounds, "Times each hostile sample is sent, per burst");
  app.add_option("--duration-s", duration_s, "Repeat the bursts for this long (0: one burst)");
  app.add_option("--answer-robot", answer_robot, "Then send it a command of kind 42");
  app.add_option("--timeout-s", timeout_s, "For the readers to match, then for the answer");
  app.add_option("--readers", readers, "Wait until each topic has this many readers matched");
  CLI11_PARSE(app, argc, argv);
  try {
    dt::DdsParticipant typed_participant(config, std::string("hostile ") + kEscapes);
    dt::DdsParticipant raw_participant(config, "hostile raw");
    const Writers typed = typed_writers(*typed_participant.get());
    const Writers raw = raw_writers(*raw_participant.get());
    // Every reader of the processes under test: --readers per topic (the least count), so
    // that nothing is sent before they listen.
    const auto match_deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                   std::chrono::duration<double>(timeout_s));
    wait_matched(typed, readers, match_deadline);
    wait_matched(raw, readers, match_deadline);
    std::mt19937 random(12345);
    Counts c;
    const auto end = Clock::now() + std::chrono::duration<double>(duration_s);
    do {
      send_typed(typed, victim, rounds, c);
      send_raw(raw, rounds, random, c);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } while (Clock::now() < end);
    std::printf("hostile peer: %d samples sent, %d refused by the writers\n", c.sent, c.failed);
    std::fflush(stdout);
    if (!answer_robot.empty()) {
      return expect_refusal(*typed_participant.get(), typed, answer_robot, timeout_s);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hostile peer: %s\n", e.what());
    return 1;
  }
  return 0;
}
