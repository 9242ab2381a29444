#include "ddmr/telemetry/monitor_lines.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <numbers>

#include "ddmr/telemetry/fleet_table.hpp"
#include "ddmr/telemetry/wire_enums.hpp"
#include "ddmr/text/untrusted_text.hpp"

namespace ddmr::telemetry {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr std::string_view kCut = "...";

// printf onto the end of `out`, whatever the length (the fields are escaped and cut).
[[gnu::format(printf, 2, 3)]] void appendf(std::string& out, const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, args);
  va_end(args);
  if (n > 0) {
    const std::size_t at = out.size();
    out.resize(at + static_cast<std::size_t>(n) + 1);
    std::vsnprintf(out.data() + at, static_cast<std::size_t>(n) + 1, fmt, again);
    out.resize(at + static_cast<std::size_t>(n));
  }
  va_end(again);
}

// The shared rule, with the bytes of `also` written as \xHH too (a separator of the field's
// format); at most `max_bytes`, cut at a whole escape and marked as the rule cuts.
std::string escaped_field(std::string_view untrusted, std::size_t max_bytes,
                          std::string_view also) {
  const auto piece = [&](char c, char(&e)[8]) {
    if (also.find(c) != std::string_view::npos) {
      std::snprintf(e, sizeof e, "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(c)));
    } else {
      (void)text::escape_into(std::string_view(&c, 1), e, sizeof e);
    }
    return std::string_view(e);
  };
  char e[8];
  std::size_t total = 0;
  for (const char c : untrusted) {
    total += piece(c, e).size();
    if (total > max_bytes) {
      break;  // it is cut: how much longer does not matter (4 KiB costs what 256 bytes do)
    }
  }
  const bool cut = total > max_bytes;
  const std::size_t budget =
      !cut ? max_bytes : (max_bytes >= kCut.size() ? max_bytes - kCut.size() : 0);
  std::string out;
  out.reserve(std::min(total, max_bytes));
  for (const char c : untrusted) {
    const std::string_view p = piece(c, e);
    if (out.size() + p.size() > budget) {
      break;
    }
    out += p;
  }
  if (cut && max_bytes >= kCut.size()) {
    out += kCut;
  }
  return out;
}

// `robot=ID`: one whitespace-free token.
std::string id_token(std::string_view id) {
  if (id.empty()) {
    return "\"\"";
  }
  return escaped_field(id, kLineIdMaxBytes, " ");
}

// The inside of a `key="..."` field.
std::string quoted_text(std::string_view t) {
  return text::escaped(t, kLineTextMaxBytes);
}

}  // namespace

std::string format_state_line(const RobotState& s) {
  std::string out;
  appendf(out,
          "state robot=%s cycle=%llu t=%.3f x=%.6f y=%.6f theta=%.6f e_mm=%.3f e_theta_deg=%.3f "
          "kp=%.4f ki=%.4f kd=%.4f v=%.4f omega=%.4f link=%s state=%s\n",
          id_token(s.robot_id()).c_str(), static_cast<unsigned long long>(s.cycle()), s.t_s(),
          s.x_m(), s.y_m(), s.theta_rad(), s.e_m() * 1e3, s.e_theta_rad() * kDeg, s.kp(), s.ki(),
          s.kd(), s.v_m_s(), s.omega_rad_s(), to_string(s.link_health()), to_string(s.run_state()));
  return out;
}

std::string format_event_line(const Event& e) {
  std::string out;
  appendf(out, "event robot=%s number=%u kind=%s text=\"%s\"\n", id_token(e.robot_id()).c_str(),
          e.number(), to_string(e.kind()), quoted_text(e.text()).c_str());
  return out;
}

std::string format_stats_line(const LoopStats& l) {
  std::string out;
  appendf(out,
          "stats robot=%s cycles=%llu overruns=%llu wake_p99_us=%.0f link_losses=%llu "
          "link_state=%s board_boot=%08x count_epoch=%08x odometry_epoch=%u crc=%llu "
          "gaps=%llu reconnects=%llu board_restarts=%llu link_error=\"%s\" board=\"%s\"\n",
          id_token(l.robot_id()).c_str(), static_cast<unsigned long long>(l.cycles()),
          static_cast<unsigned long long>(l.overruns()), l.wake_p99_us(),
          static_cast<unsigned long long>(l.link_faults()), to_string(l.link_state()),
          l.board_boot_id(), l.board_count_epoch(), l.odometry_epoch(),
          static_cast<unsigned long long>(l.crc_errors()),
          static_cast<unsigned long long>(l.sequence_gaps()),
          static_cast<unsigned long long>(l.reconnects()),
          static_cast<unsigned long long>(l.board_restarts()),
          quoted_text(l.link_error().c_str()).c_str(), quoted_text(l.link_event().c_str()).c_str());
  return out;
}

std::string_view state_csv_header() noexcept {
  return "robot_id,stamp_ns,cycle,t,x,y,theta,ref_x,ref_y,ref_theta,e_x,e_y,e_theta,e,kp,ki,kd,"
         "v,omega,wheel_left_cmd,wheel_right_cmd,wheel_left,wheel_right,link,state\n";
}

std::string format_state_csv_row(const RobotState& s) {
  std::string out;
  appendf(out,
          "%s,%llu,%llu,%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
          "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%u,%u\n",
          escaped_field(s.robot_id(), kLineIdMaxBytes, ",\"").c_str(),
          static_cast<unsigned long long>(s.stamp_ns()), static_cast<unsigned long long>(s.cycle()),
          s.t_s(), s.x_m(), s.y_m(), s.theta_rad(), s.ref_x_m(), s.ref_y_m(), s.ref_theta_rad(),
          s.e_x_m(), s.e_y_m(), s.e_theta_rad(), s.e_m(), s.kp(), s.ki(), s.kd(), s.v_m_s(),
          s.omega_rad_s(), s.wheel_left_cmd_rad_s(), s.wheel_right_cmd_rad_s(),
          s.wheel_left_rad_s(), s.wheel_right_rad_s(), static_cast<unsigned>(s.link_health()),
          static_cast<unsigned>(s.run_state()));
  return out;
}

const RosterEntry* shown_robot(const FleetRoster& roster, std::string_view robot) {
  if (!robot.empty()) {
    return roster.find(robot);
  }
  for (const RosterEntry& r : roster.robots()) {
    if (!r.gone) {
      return &r;
    }
  }
  return roster.robots().empty() ? nullptr : &roster.robots().front();
}

std::string format_live_view(const FleetRoster& roster, std::int64_t now_ns,
                             const std::deque<Event>& events, const LiveViewHeader& header) {
  std::string out;
  appendf(out, "ddmr monitor  domain %d  robot %s  samples %llu\n\n", header.domain,
          header.robot.empty() ? "(all)" : text::escaped(header.robot).c_str(),
          static_cast<unsigned long long>(header.samples));
  out += format_fleet_table(roster, now_ns);
  out += '\n';
  const RosterEntry* shown = shown_robot(roster, header.robot);
  const RobotState* s = shown != nullptr && shown->state ? &*shown->state : nullptr;
  const LoopStats* l = shown != nullptr && shown->stats ? &*shown->stats : nullptr;
  if (s != nullptr) {
    appendf(out, "robot %-12s  state %-8s  link %-8s  t %7.2f s  progress %5.1f %%\n",
            text::escaped(s->robot_id()).c_str(), to_string(s->run_state()),
            to_string(s->link_health()), s->t_s(), 100.0 * s->progress());
    appendf(out, "pose       x %8.4f m  y %8.4f m  theta %8.3f deg\n", s->x_m(), s->y_m(),
            s->theta_rad() * kDeg);
    appendf(out, "reference  x %8.4f m  y %8.4f m  theta %8.3f deg  v %6.3f m/s  w %6.3f rad/s\n",
            s->ref_x_m(), s->ref_y_m(), s->ref_theta_rad() * kDeg, s->ref_v_m_s(),
            s->ref_omega_rad_s());
    appendf(out, "error      e %8.3f mm  e_x %8.3f mm  e_y %8.3f mm  e_theta %7.3f deg\n",
            s->e_m() * 1e3, s->e_x_m() * 1e3, s->e_y_m() * 1e3, s->e_theta_rad() * kDeg);
    appendf(out, "gains      K_P %9.4f  K_I %9.4f  K_D %9.4f\n", s->kp(), s->ki(), s->kd());
    appendf(out, "wheels     cmd L %7.3f R %7.3f rad/s   measured L %7.3f R %7.3f rad/s\n",
            s->wheel_left_cmd_rad_s(), s->wheel_right_cmd_rad_s(), s->wheel_left_rad_s(),
            s->wheel_right_rad_s());
  } else {
    out += "(no robot state yet)\n";
  }
  if (l != nullptr) {
    appendf(out,
            "\nloop       %llu cycles  %llu overruns  wake p50 %.0f p99 %.0f p99.9 %.0f max %.0f us"
            "  exec p99 %.0f us\n",
            static_cast<unsigned long long>(l->cycles()),
            static_cast<unsigned long long>(l->overruns()), l->wake_p50_us(), l->wake_p99_us(),
            l->wake_p999_us(), l->wake_max_us(), l->exec_p99_us());
    appendf(out,
            "drops      sensor %llu  command %llu  telemetry %llu  dds %llu   link losses %llu\n",
            static_cast<unsigned long long>(l->sensor_drops()),
            static_cast<unsigned long long>(l->command_drops()),
            static_cast<unsigned long long>(l->telemetry_drops()),
            static_cast<unsigned long long>(l->dds_drops()),
            static_cast<unsigned long long>(l->link_faults()));
    appendf(out,
            "link       %s  board boot %08x  count epoch %08x  odometry epoch %u  crc %llu  "
            "gaps %llu  reconnects %llu  restarts %llu\n",
            to_string(l->link_state()), l->board_boot_id(), l->board_count_epoch(),
            l->odometry_epoch(), static_cast<unsigned long long>(l->crc_errors()),
            static_cast<unsigned long long>(l->sequence_gaps()),
            static_cast<unsigned long long>(l->reconnects()),
            static_cast<unsigned long long>(l->board_restarts()));
    if (l->link_error().c_str()[0] != '\0') {
      appendf(out, "           last error: %s\n", quoted_text(l->link_error().c_str()).c_str());
    }
    if (l->link_event().c_str()[0] != '\0') {
      appendf(out, "           board: %s\n", quoted_text(l->link_event().c_str()).c_str());
    }
  }
  out += "\nevents\n";
  for (const Event& e : events) {
    appendf(out, "  %-12s #%-3u %-13s %s\n", text::escaped(e.robot_id(), 12).c_str(), e.number(),
            to_string(e.kind()), quoted_text(e.text()).c_str());
  }
  return out;
}

}  // namespace ddmr::telemetry
