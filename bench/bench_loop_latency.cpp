// Control-loop wake-up latency, measured as cyclictest measures it: a SCHED_FIFO thread
// sleeps to absolute CLOCK_MONOTONIC release times and records actual minus planned wake-up.
// This runs ddmr's own rt::PeriodicLoop on an rt::RtThread with an empty cycle. Like
// cyclictest (unless its --laptop), it holds /dev/cpu_dma_latency at 0 while it runs, which
// keeps idle CPUs out of their deeper (slower to leave) idle states; --no-dma-latency does not
// (ddmr run's default, run.hold_cpu_dma_latency: false).
// Usage: bench_loop_latency --rate-hz N --cycles N [--priority P] [--cpu C] [--no-dma-latency]
//        [--json FILE] [--histogram FILE]

#include <CLI/CLI.hpp>
#include <cstdio>
#include <vector>

#include "bench_stats.hpp"
#include "ddmr/rt/periodic_loop.hpp"
#include "ddmr/rt/process_setup.hpp"
#include "ddmr/rt/rt_thread.hpp"

int main(int argc, char** argv) {
  double rate_hz = 1000;
  long cycles = 10000;
  int priority = 80;
  int cpu = 1;
  std::string json, histogram, label = "ddmr PeriodicLoop";
  CLI::App app{"Control-loop wake-up latency (cyclictest's method) of rt::PeriodicLoop"};
  app.add_option("--rate-hz", rate_hz);
  app.add_option("--cycles", cycles);
  app.add_option("--priority", priority);
  app.add_option("--cpu", cpu);
  app.add_option("--json", json);
  app.add_option("--histogram", histogram, "Write bucket_us,count");
  app.add_option("--label", label);
  bool no_dma_latency = false;
  app.add_flag("--no-dma-latency", no_dma_latency,
               "Do not hold /dev/cpu_dma_latency at 0 (cyclictest --laptop)");
  CLI11_PARSE(app, argc, argv);

  ddmr::rt::ProcessSetup process({true, !no_dma_latency});
  for (const auto& w : process.warnings()) {
    std::fprintf(stderr, "bench_loop_latency: %s\n", w.c_str());
  }
  ddmr::rt::PeriodicLoop loop(
      {static_cast<std::int64_t>(1e9 / rate_hz), ddmr::rt::OverrunPolicy::kSkipKeepPhase, 100000});
  std::vector<double> wake_us;
  wake_us.reserve(static_cast<std::size_t>(cycles));
  std::atomic<bool> stop{false};
  ddmr::rt::ThreadSpec spec;
  spec.name = "bench-loop";
  spec.policy = ddmr::rt::SchedPolicy::kFifo;
  spec.priority = priority;
  spec.cpu = cpu;
  ddmr::rt::RtThread t(
      spec,
      [&] {
        loop.run(
            [&](const ddmr::rt::CycleInfo& info) {
              wake_us.push_back(static_cast<double>(info.woke_ns - info.planned_ns) / 1e3);
              return static_cast<long>(info.index) + 1 < cycles;
            },
            stop);
      },
      false);
  t.join();
  const auto s = ddmr::bench::stats_of(
      label + " @ " + std::to_string(static_cast<int>(rate_hz)) + " Hz", wake_us);
  ddmr::bench::print_row(s);
  if (!t.report().realtime) {
    std::printf("  (not SCHED_FIFO: %s)\n", t.report().warning.c_str());
  }
  ddmr::bench::write_json(json, {ddmr::bench::json_of(s, "us")});
  if (!histogram.empty()) {
    if (std::FILE* f = std::fopen(histogram.c_str(), "w"); f != nullptr) {
      std::fprintf(f, "bucket_us,count\n");
      const auto& h = loop.wake_latency();
      for (std::size_t i = 0; i <= h.bucket_count(); ++i) {
        if (h.bucket(i) != 0) {
          std::fprintf(f, "%zu,%llu\n", i, static_cast<unsigned long long>(h.bucket(i)));
        }
      }
      std::fclose(f);
    }
  }
  return 0;
}
