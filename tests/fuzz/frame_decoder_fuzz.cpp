// libFuzzer target for the frame decoder and the message parsers.
// Invariants: no crash or sanitizer report on any input; every accepted frame fits its
// buffer, and re-encoding it decodes to the same frame.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "ddmr/protocol/frame.hpp"
#include "ddmr/protocol/messages.hpp"

using namespace ddmr::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FrameDecoder decoder;
  for (std::size_t i = 0; i < size; ++i) {
    if (decoder.feed(data[i]) != kDecodeFrame) {
      continue;
    }
    const Frame f = decoder.frame();
    if (f.length > kMaxPayload) {
      std::abort();
    }
    HelloMsg h;
    WheelCommandMsg c;
    SensorReportMsg r;
    HeartbeatMsg b;
    StatusMsg s;
    (void)unpack_hello(f.payload, f.length, &h);
    (void)unpack_wheel_command(f.payload, f.length, &c);
    (void)unpack_sensor_report(f.payload, f.length, &r);
    (void)unpack_heartbeat(f.payload, f.length, &b);
    (void)unpack_status(f.payload, f.length, &s);
    if (f.version == kProtocolVersion) {
      std::uint8_t wire[kMaxWireFrame];
      const std::size_t n =
          encode_frame(f.type, f.sequence, f.payload, f.length, wire, sizeof wire);
      FrameDecoder again;
      DecodeResult last = kDecodeNone;
      for (std::size_t k = 0; k < n; ++k) {
        last = again.feed(wire[k]);
      }
      if (last != kDecodeFrame || again.frame().type != f.type ||
          again.frame().sequence != f.sequence || again.frame().length != f.length ||
          std::memcmp(again.frame().payload, f.payload, f.length) != 0) {
        std::abort();
      }
    }
  }
  return 0;
}
