#pragma once

// The address of a Fast DDS Discovery Server (`telemetry.discovery_server`, `--discovery-server`
// of run, monitor and ctl; docs/telemetry.md, "Discovery"): "IPV4:PORT", the server started as
// `fastdds discovery -i 0 -l IPV4 -p PORT`.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace ddmr::scenario {

struct DiscoveryServerAddress {
  std::array<std::uint8_t, 4> ipv4{};
  std::uint16_t port = 0;
};

/// The address in `text` ("192.168.1.10:11811"), or nothing with `why` set. The host is a
/// dotted IPv4 address (no names: the robot must not depend on a resolver to start), the
/// port 1..65535; 0.0.0.0 is refused (a server listens there, a client cannot reach it).
[[nodiscard]] std::optional<DiscoveryServerAddress> parse_discovery_server(const std::string& text,
                                                                           std::string& why);

}  // namespace ddmr::scenario
