#include "ddmr/telemetry/telemetry_messages.hpp"

#include "ddmr/telemetry/wire_enums.hpp"

namespace ddmr::telemetry {

void fill_robot_state(const runtime::StateSample& s, double progress, std::uint64_t stamp_ns,
                      RobotState& m) {
  m.stamp_ns(stamp_ns);
  m.cycle(s.cycle);
  m.t_s(s.record.t_s);
  m.progress(progress);
  m.x_m(s.record.estimate.x_m);
  m.y_m(s.record.estimate.y_m);
  m.theta_rad(s.record.estimate.theta_rad);
  m.v_m_s(s.record.command.v_m_s);
  m.omega_rad_s(s.record.command.omega_rad_s);
  m.ref_x_m(s.record.reference.x_m);
  m.ref_y_m(s.record.reference.y_m);
  m.ref_theta_rad(s.record.reference.theta_rad);
  m.ref_v_m_s(s.record.reference.v_m_s);
  m.ref_omega_rad_s(s.record.reference.omega_rad_s);
  m.e_x_m(s.record.error.x_m);
  m.e_y_m(s.record.error.y_m);
  m.e_theta_rad(s.record.error.theta_rad);
  m.e_m(s.record.position_error_m);
  m.kp(s.record.gains.kp);
  m.ki(s.record.gains.ki);
  m.kd(s.record.gains.kd);
  m.wheel_left_cmd_rad_s(s.record.wheel_command.left_rad_s);
  m.wheel_right_cmd_rad_s(s.record.wheel_command.right_rad_s);
  m.wheel_left_rad_s(s.record.wheel_measured.left_rad_s);
  m.wheel_right_rad_s(s.record.wheel_measured.right_rad_s);
  m.link_health(to_wire(s.link));
  m.run_state(run_state_to_wire(s));
  const estimation::PoseCovariance& cov = s.record.estimate_covariance;
  m.cov_xx_m2(cov.xx_m2);
  m.cov_xy_m2(cov.xy_m2);
  m.cov_yy_m2(cov.yy_m2);
  m.cov_x_theta_m_rad(cov.x_theta_m_rad);
  m.cov_y_theta_m_rad(cov.y_theta_m_rad);
  m.cov_theta_theta_rad2(cov.theta_theta_rad2);
}

void fill_loop_stats(const runtime::LoopReport& r, std::uint64_t stamp_ns, std::uint64_t dds_drops,
                     std::uint64_t rejected, LoopStats& m) {
  m.stamp_ns(stamp_ns);
  m.cycles(r.cycles);
  m.overruns(r.overruns);
  m.wake_p50_us(r.wake_p50_us);
  m.wake_p99_us(r.wake_p99_us);
  m.wake_p999_us(r.wake_p999_us);
  m.wake_max_us(r.wake_max_us);
  m.exec_p50_us(r.exec_p50_us);
  m.exec_p99_us(r.exec_p99_us);
  m.exec_max_us(r.exec_max_us);
  m.sensor_drops(r.sensor_drops);
  m.command_drops(r.command_drops);
  m.telemetry_drops(r.telemetry_drops);
  m.dds_drops(dds_drops);
  m.link_faults(r.link_faults);
  const hal::LinkStatus& ls = r.link_status;
  m.link_state(to_wire(ls.state));
  m.board_boot_id(ls.boot_id);
  m.board_count_epoch(ls.count_epoch);
  m.board_reset_cause(ls.reset_cause);
  m.odometry_epoch(ls.odometry_epoch);
  m.crc_errors(r.link.crc_errors);
  m.sequence_gaps(r.link.sequence_gaps);
  m.reconnects(r.link.reconnects);
  m.board_restarts(r.link.board_restarts);
  m.dropped_reports(r.link.dropped_reports);
  m.link_error(ls.last_error);
  m.link_event(ls.last_event);
  m.rejected_samples(rejected);
}

void fill_event(runtime::EventKind kind, const std::string& text,
                const runtime::CommandOutcome* answered, std::uint64_t stamp_ns,
                std::uint32_t number, Event& m) {
  m.stamp_ns(stamp_ns);
  m.number(number);
  m.kind(to_wire(kind));
  m.text(text);
  if (answered != nullptr) {
    m.command_writer(answered->command.writer_guid);
    m.command_number(answered->command.sequence);
  }
}

}  // namespace ddmr::telemetry
