// DDS one-way latency from a state-sample publish to a subscriber in another process, at
// 1 kHz: ddmr's path (DdsTelemetry::on_state filling and writing RobotState with its QoS)
// against the floor, a bare Fast DDS writer of the same type with default QoS. The
// subscriber is a plain reader with a listener, as `ddmr monitor` reads. Both ends stamp
// with CLOCK_MONOTONIC (same machine). With --keystore (docs/security.md) both ends are
// secured: the publishers with enclave "robot", the subscriber with "monitor". Also the
// discovery time: from the bare publisher's participant creation to its writer matching the
// subscriber (which has been up for 2 s).
// Usage: bench_dds_latency --profile FILE.xml --label NAME [--samples N] [--json FILE]
//                          [--keystore DIR]

#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fstream>
#include <thread>
#include <vector>

#include "bench_stats.hpp"
#include "ddmr/rt/monotonic_clock.hpp"
#include "ddmr/telemetry/dds_participant.hpp"
#include "ddmr/telemetry/dds_telemetry.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetryPubSubTypes.h"

using namespace eprosima::fastdds::dds;

namespace {

// The stamp rides in `cycle` (monotonic ns), so both paths carry the same bytes.
class Listener : public DataReaderListener {
 public:
  explicit Listener(std::size_t expected) { latencies.reserve(expected); }
  void on_data_available(DataReader* reader) override {
    ddmr::telemetry::RobotState s;
    SampleInfo info;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        latencies.push_back(
            static_cast<double>(ddmr::rt::monotonic_ns() - static_cast<std::int64_t>(s.cycle())) /
            1e3);
        count.fetch_add(1);
      }
    }
  }
  std::vector<double> latencies;
  std::atomic<std::size_t> count{0};
};

int subscriber(const ddmr::telemetry::DdsConfig& c, std::size_t samples, const std::string& out) {
  ddmr::telemetry::DdsParticipant p(c, "bench subscriber");
  TypeSupport type(new ddmr::telemetry::RobotStatePubSubType());
  type.register_type(p.get());
  Topic* topic =
      p.get()->create_topic(ddmr::telemetry::kStateTopic, type.get_type_name(), TOPIC_QOS_DEFAULT);
  Subscriber* sub = p.get()->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  DataReaderQos q = DATAREADER_QOS_DEFAULT;
  q.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
  q.history().depth = 64;
  Listener listener(samples);
  DataReader* reader = sub->create_datareader(topic, q, &listener);
  // Until all arrived, or 1.5 s passed without a new one (best effort may lose a few),
  // or 20 s in all.
  const auto start = std::chrono::steady_clock::now();
  auto last_change = start;
  std::size_t last_count = 0;
  while (listener.count.load() < samples) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const auto now = std::chrono::steady_clock::now();
    const std::size_t n = listener.count.load();
    if (n != last_count) {
      last_count = n;
      last_change = now;
    } else if ((n > 0 && now - last_change > std::chrono::milliseconds(1500)) ||
               now - start > std::chrono::seconds(20)) {
      break;
    }
  }
  reader->set_listener(nullptr);
  std::ofstream f(out);
  for (double v : listener.latencies)
    f << v << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ddmr::telemetry::DdsConfig config;
  config.domain_id = 200 + getpid() % 30;
  std::size_t samples = 5000;
  std::string label = "default";
  std::string json;
  CLI::App app{"DDS one-way latency: ddmr's publisher against a bare Fast DDS writer"};
  app.add_option("--profile", config.profile_file, "Fast DDS XML profile (config/dds/*.xml)");
  app.add_option("--label", label);
  app.add_option("--samples", samples);
  app.add_option("--json", json);
  std::string keystore;
  app.add_option("--keystore", keystore,
                 "Secure both ends with this keystore's enclaves "
                 "'robot' (publishers) and 'monitor' (subscriber)");
  CLI11_PARSE(app, argc, argv);
  ddmr::telemetry::DdsConfig sub_config = config;
  if (!keystore.empty()) {
    config.keystore = sub_config.keystore = keystore;
    config.enclave = "robot";
    sub_config.enclave = "monitor";
  }
  const std::string discovery_file = "/tmp/ddmr-bench-dds-" + std::to_string(getpid()) + "-disc";
  double discovery_ms = -1.0;
  double create_ms = -1.0;

  std::vector<std::string> objects;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  ddmr::bench::print_header("us");
  for (int mode = 0; mode < 2; ++mode) {
    const std::string file =
        "/tmp/ddmr-bench-dds-" + std::to_string(getpid()) + "-" + std::to_string(mode);
    const pid_t child = fork();
    if (child == 0) {
      _exit(subscriber(sub_config, samples, file));
    }
    std::this_thread::sleep_for(std::chrono::seconds(2));  // discovery
    // The publisher is a process of its own too: Fast DDS's singletons do not survive a fork
    // of a process that already used them.
    const pid_t publisher = fork();
    if (publisher == 0) {
      std::unique_ptr<ddmr::telemetry::DdsTelemetry> ours;
      std::unique_ptr<ddmr::telemetry::DdsParticipant> bare_p;
      DataWriter* bare = nullptr;
      if (mode == 0) {
        ours = std::make_unique<ddmr::telemetry::DdsTelemetry>(config);
      } else {
        const std::int64_t t_start = ddmr::rt::monotonic_ns();
        bare_p = std::make_unique<ddmr::telemetry::DdsParticipant>(config, "bench bare");
        // Secured, creating the participant includes the fail-closed checks of the enclave
        // (openssl runs): timed apart from discovery.
        const std::int64_t t0 = ddmr::rt::monotonic_ns();
        TypeSupport type(new ddmr::telemetry::RobotStatePubSubType());
        type.register_type(bare_p->get());
        Topic* topic = bare_p->get()->create_topic(ddmr::telemetry::kStateTopic,
                                                   type.get_type_name(), TOPIC_QOS_DEFAULT);
        Publisher* pub = bare_p->get()->create_publisher(PUBLISHER_QOS_DEFAULT);
        DataWriterQos q = DATAWRITER_QOS_DEFAULT;
        q.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
        bare = pub->create_datawriter(topic, q);
        PublicationMatchedStatus matched;
        while (bare->get_publication_matched_status(matched) == ReturnCode_t::RETCODE_OK &&
               matched.current_count == 0 && ddmr::rt::monotonic_ns() - t0 < 20'000'000'000) {
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        std::ofstream(discovery_file) << static_cast<double>(ddmr::rt::monotonic_ns() - t0) / 1e6
                                      << ' ' << static_cast<double>(t0 - t_start) / 1e6 << '\n';
      }
      std::this_thread::sleep_for(std::chrono::seconds(1));  // matching
      ddmr::runtime::StateSample s;
      ddmr::telemetry::RobotState m;
      m.robot_id("ddmr");
      std::int64_t next = ddmr::rt::monotonic_ns();
      for (std::size_t i = 0; i < samples + 200; ++i) {
        next += 1'000'000;  // 1 kHz
        ddmr::rt::sleep_until_ns(next);
        const std::int64_t now = ddmr::rt::monotonic_ns();
        if (mode == 0) {
          s.cycle = static_cast<std::uint64_t>(now);
          s.record.t_s = static_cast<double>(i) * 1e-3;
          ours->on_state(s, 0.5);
        } else {
          m.cycle(static_cast<std::uint64_t>(now));
          m.t_s(static_cast<double>(i) * 1e-3);
          bare->write(&m);
        }
      }
      _exit(0);
    }
    int status = 0;
    waitpid(publisher, &status, 0);
    waitpid(child, &status, 0);
    std::vector<double> v;
    std::ifstream f(file);
    for (double x; f >> x;)
      v.push_back(x);
    std::remove(file.c_str());
    // The first 200 samples are warm-up (matching, first-touch allocations).
    if (v.size() > 200)
      v.erase(v.begin(), v.begin() + 200);
    const auto st =
        ddmr::bench::stats_of(label + (mode == 0 ? ": ddmr publisher" : ": bare Fast DDS"), v);
    ddmr::bench::print_row(st);
    objects.push_back(ddmr::bench::json_of(st, "us"));
    if (mode == 1) {
      std::ifstream(discovery_file) >> discovery_ms >> create_ms;
      std::remove(discovery_file.c_str());
    }
  }
  // One sample: a time, not a distribution (scripts/bench repeats the program for more).
  std::printf(
      "%s: discovery, participant created -> writer matched: %.1f ms (creating it: %.1f ms)\n",
      label.c_str(), discovery_ms, create_ms);
  objects.push_back(
      ddmr::bench::json_of(ddmr::bench::stats_of(label + ": discovery", {discovery_ms}), "ms"));
  objects.push_back(ddmr::bench::json_of(
      ddmr::bench::stats_of(label + ": participant creation", {create_ms}), "ms"));
  ddmr::bench::write_json(json, objects);
  return 0;
}
