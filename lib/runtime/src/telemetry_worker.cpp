#include "ddmr/runtime/telemetry_worker.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "ddmr/estimation/estimate_health.hpp"
#include "ddmr/rt/monotonic_clock.hpp"
#include "ddmr/runtime/run_state.hpp"
#include "ddmr/text/untrusted_text.hpp"

namespace ddmr::runtime {

TelemetryWorker::TelemetryWorker(rt::SpscQueue<StateSample>& samples, const rt::PeriodicLoop& loop,
                                 const trajectory::NurbsCurve& curve,
                                 const TelemetryWorkerConfig& config)
    : queue_(samples),
      loop_(loop),
      config_(config),
      sink_(config.sink),
      recorder_(config.recorder),
      metrics_(curve, config.reference_duration_s, config.reference_length_m) {
  if (!config_.csv_path.empty()) {
    csv_.open(config_.csv_path);
    if (!csv_) {
      throw std::runtime_error("cannot write " + config_.csv_path);
    }
    csv_ << runlog::csv_header() << '\n';
  }
  status_is_tty_ = config_.status_out != nullptr && isatty(fileno(config_.status_out)) == 1;
}

template <typename Send>
void TelemetryWorker::to_sink(Send&& send) noexcept {
  to_one(sink_, sink_error_, "telemetry", send);
  to_one(recorder_, recorder_error_, "recording", send);
}

template <typename Send>
void TelemetryWorker::to_one(TelemetrySink*& which, std::string& error, const char* what,
                             Send&& send) noexcept {
  if (which == nullptr) {
    return;
  }
  // The exception's text is copied inside its handler: it dies with the exception.
  char why[160] = "an unknown exception";
  try {
    send(*which);
    return;
  } catch (const std::exception& e) {
    text::escape_into(e.what(), why, sizeof why);
  } catch (...) {
  }
  which = nullptr;
  char line[256];
  std::snprintf(line, sizeof line, "%s stopped at t = %.2f s: %s", what, last_.record.t_s, why);
  try {
    error = line;
  } catch (...) {
  }
  std::fprintf(stderr, "ddmr run: %s; the run goes on without it\n", line);
}

void TelemetryWorker::derive_events(const StateSample& s) {
  if (sink_ == nullptr && recorder_ == nullptr) {
    return;
  }
  char text[320];
  if (!started_) {
    started_ = true;
    std::snprintf(text, sizeof text, "tracking started: %.1f s, %.2f m",
                  config_.reference_duration_s, config_.reference_length_m);
    to_sink([&](TelemetrySink& k) { k.on_event(EventKind::kStart, text); });
  }
  const auto holding = static_cast<std::uint8_t>(RunState::kHolding);
  const auto tracking = static_cast<std::uint8_t>(RunState::kTracking);
  if (s.run_state == holding && last_run_state_ != holding) {
    std::snprintf(text, sizeof text, "link lost at t = %.2f s: wheels commanded to zero",
                  s.record.t_s);
    to_sink([&](TelemetrySink& k) { k.on_event(EventKind::kLinkLost, text); });
  } else if (s.run_state == tracking && last_run_state_ == holding) {
    std::snprintf(text, sizeof text, "link restored at t = %.2f s: tracking resumed", s.record.t_s);
    to_sink([&](TelemetrySink& k) { k.on_event(EventKind::kLinkRestored, text); });
  }
  derive_estimate_event(s);
  if (s.final) {
    if (s.run_state == static_cast<std::uint8_t>(RunState::kFault)) {
      std::snprintf(text, sizeof text, "fault at t = %.2f s: %s; motors stopped", s.record.t_s,
                    describe(static_cast<Fault>(s.fault)));
      to_sink([&](TelemetrySink& k) {
        k.on_event(s.fault == static_cast<std::uint8_t>(Fault::kEstimateLost)
                       ? EventKind::kEstimateLost
                       : EventKind::kFault,
                   text);
      });
    } else if (s.stop_requested) {
      std::snprintf(text, sizeof text, "stopped on request at t = %.2f s", s.record.t_s);
      to_sink([&](TelemetrySink& k) { k.on_event(EventKind::kStopped, text); });
    } else {
      std::snprintf(text, sizeof text, "trajectory completed at t = %.2f s", s.record.t_s);
      to_sink([&](TelemetrySink& k) { k.on_event(EventKind::kCompleted, text); });
    }
  }
  last_run_state_ = s.run_state;
}

void TelemetryWorker::derive_estimate_event(const StateSample& s) {
  // Degraded (or its reason changed) and back to ok; lost is the fault's event.
  const auto degraded = static_cast<std::uint8_t>(estimation::EstimateLevel::kDegraded);
  const auto ok = static_cast<std::uint8_t>(estimation::EstimateLevel::kOk);
  char text[320];
  if (s.estimate_level == degraded &&
      (last_estimate_level_ != degraded || s.estimate_reason != last_estimate_reason_)) {
    std::snprintf(
        text, sizeof text, "estimate degraded at t = %.2f s: %s", s.record.t_s,
        estimation::reason_text(static_cast<estimation::EstimateReason>(s.estimate_reason)));
    to_sink([&](TelemetrySink& k) { k.on_event(EventKind::kEstimateDegraded, text); });
  } else if (s.estimate_level == ok && last_estimate_level_ == degraded) {
    std::snprintf(text, sizeof text, "estimate ok again at t = %.2f s: the sensors agree",
                  s.record.t_s);
    to_sink([&](TelemetrySink& k) { k.on_event(EventKind::kEstimateRecovered, text); });
  }
  last_estimate_level_ = s.estimate_level;
  last_estimate_reason_ = s.estimate_reason;
}

void TelemetryWorker::take_link_status(const hal::LinkStatus& s) {
  if (s.last_event[0] != '\0' && std::strcmp(s.last_event, link_.last_event) != 0) {
    to_sink([&](TelemetrySink& k) { k.on_event(EventKind::kBoardEvent, s.last_event); });
  }
  if (s.last_error[0] != '\0' && std::strcmp(s.last_error, link_.last_error) != 0) {
    to_sink([&](TelemetrySink& k) { k.on_event(EventKind::kLinkError, s.last_error); });
  }
  link_ = s;
  have_link_ = true;
}

void TelemetryWorker::take_outcome(const CommandOutcome& o) {
  char text[2 * OperatorCommand::kSenderBytes + 160];
  format_outcome(o, text, sizeof text);
  std::fprintf(stderr, "ddmr run: operator: %s\n", text);
  const EventKind kind = o.deadman    ? EventKind::kDeadman
                         : o.accepted ? EventKind::kCommand
                                      : EventKind::kCommandRefused;
  to_sink([&](TelemetrySink& k) { k.on_command_outcome(o, kind, text); });
}

const char* TelemetryWorker::link_state_text() {
  std::snprintf(link_text_, sizeof link_text_, "%s%s%s)", hal::to_string(link_.state),
                link_.last_error[0] != '\0' ? ": " : "", link_.last_error);
  return link_text_;
}

void TelemetryWorker::consume(const StateSample& s) {
  derive_events(s);
  if (s.final) {
    // A copy of the last sample: its events, and the final state (done, fault, stopped) on
    // the state stream, never decimated away. Not logged: the CSV has the sample already.
    const double total = config_.reference_duration_s;
    to_sink([&](TelemetrySink& k) {
      k.on_state(s, total > 0.0 ? std::min(1.0, s.record.t_s / total) : 1.0);
    });
    return;
  }
  ++samples_;
  last_ = s;
  had_truth_ = had_truth_ || s.has_truth;
  const double total = config_.reference_duration_s;
  const double progress = total > 0.0 ? std::min(1.0, s.record.t_s / total) : 1.0;
  if (sink_ != nullptr &&
      state_counter_++ % static_cast<std::uint64_t>(std::max(1, config_.state_every_n)) == 0) {
    to_one(sink_, sink_error_, "telemetry", [&](TelemetrySink& k) { k.on_state(s, progress); });
  }
  to_one(recorder_, recorder_error_, "recording",
         [&](TelemetrySink& k) { k.on_state(s, progress); });
  metrics_.add(s.record, s.saturated);
  if (csv_.is_open()) {
    runlog::write_csv_row(csv_, s.record);
    csv_ << '\n';
  }
}

std::string TelemetryWorker::latency_text() const {
  const PredictionLatency* p = config_.prediction_latency;
  if (p == nullptr || !p->compared()) {
    return {};
  }
  char text[64];
  std::snprintf(text, sizeof text, "  latency %.1f ms%s (measured %.1f)", p->used_s() * 1e3,
                p->automatic() ? " auto" : "", p->measured_s() * 1e3);
  return text;
}

void TelemetryWorker::print_status(bool final_line) {
  if (config_.status_out == nullptr || config_.status_period_s <= 0.0 ||
      status_failed_.load(std::memory_order_relaxed)) {
    return;
  }
  const double t = last_.record.t_s;
  const double total = config_.reference_duration_s;
  const double progress = total > 0.0 ? std::min(100.0, 100.0 * t / total) : 100.0;
  // The estimate's health beside the link's, when it is not ok (the reason is in the events).
  const char* estimate =
      last_.estimate_level == static_cast<std::uint8_t>(estimation::EstimateLevel::kDegraded)
          ? "  estimate degraded"
      : last_.estimate_level == static_cast<std::uint8_t>(estimation::EstimateLevel::kLost)
          ? "  estimate lost"
          : "";
  std::fprintf(config_.status_out,
               "%s[%6.1f s / %.1f s %3.0f%%] e %7.2f mm  e_theta %6.2f deg  wake p99 %4.0f us"
               "  exec max %4.0f us  overruns %llu  drops %llu%s  link %s%s%s%s%s",
               status_is_tty_ ? "\r" : "", t, total, progress, last_.record.position_error_m * 1e3,
               last_.record.heading_error_rad * 180.0 / std::numbers::pi,
               loop_.wake_latency().percentile_us(0.99),
               static_cast<double>(loop_.exec_time().max_ns()) / 1e3,
               static_cast<unsigned long long>(loop_.overruns()),
               static_cast<unsigned long long>(queue_.drops()), latency_text().c_str(),
               std::string(hal::to_string(last_.link)).c_str(),
               // Why a link is held: the link's own state and its last error.
               have_link_ && link_.state != hal::LinkState::kActive ? " (" : "",
               have_link_ && link_.state != hal::LinkState::kActive ? link_state_text() : "",
               estimate, status_is_tty_ && !final_line ? "   " : "\n");
  if (std::fflush(config_.status_out) != 0 || std::ferror(config_.status_out) != 0) {
    status_failed_.store(true, std::memory_order_relaxed);
  }
}

void TelemetryWorker::run(const std::atomic<bool>& control_done) {
  const auto period_ns = static_cast<std::int64_t>(config_.status_period_s * 1e9);
  std::int64_t next_status = rt::monotonic_ns() + period_ns;
  std::int64_t next_stats = rt::monotonic_ns() + 1'000'000'000;
  StateSample s;
  hal::LinkStatus ls;
  CommandOutcome outcome;
  for (;;) {
    bool any = false;
    while (config_.link_status != nullptr && config_.link_status->try_pop(ls)) {
      take_link_status(ls);
    }
    while (config_.operator_outcomes != nullptr && config_.operator_outcomes->try_pop(outcome)) {
      take_outcome(outcome);
    }
    while (queue_.try_pop(s)) {
      consume(s);
      any = true;
    }
    const std::int64_t now = rt::monotonic_ns();
    if (period_ns > 0 && now >= next_status && samples_ > 0) {
      print_status(false);
      next_status = now + period_ns;
    }
    if (now >= next_stats && (sink_ != nullptr || recorder_ != nullptr) && config_.loop_stats) {
      LoopReport r = config_.loop_stats();
      r.link_status = link_;
      to_sink([&](TelemetrySink& k) { k.on_loop_stats(r); });
      next_stats = now + 1'000'000'000;
    }
    if (control_done.load(std::memory_order_acquire) && !any && queue_.size_approx() == 0) {
      break;
    }
    if (!any) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  if (samples_ > 0) {
    print_status(true);
  }
  while (config_.link_status != nullptr && config_.link_status->try_pop(ls)) {
    take_link_status(ls);
  }
  while (config_.operator_outcomes != nullptr && config_.operator_outcomes->try_pop(outcome)) {
    take_outcome(outcome);
  }
  if ((sink_ != nullptr || recorder_ != nullptr) && config_.loop_stats) {
    LoopReport r = config_.loop_stats();
    r.link_status = link_;
    to_sink([&](TelemetrySink& k) { k.on_loop_stats(r); });
  }
  if (csv_.is_open()) {
    csv_.flush();
  }
}

}  // namespace ddmr::runtime
