#ifndef DDMR_PROTOCOL_FRAME_HPP
#define DDMR_PROTOCOL_FRAME_HPP

// Framing (docs/protocol.md): [version, type, seq lo, seq hi, length, payload..., crc32 LE],
// COBS-encoded, then a 0x00 delimiter. Shared by host and firmware: no heap, no exceptions.

#include <stddef.h>
#include <stdint.h>

namespace ddmr {
namespace protocol {

#ifndef DDMR_PROTOCOL_VERSION
#define DDMR_PROTOCOL_VERSION 2
#endif
/// Overridable at build time only to build a deliberately incompatible firmware for tests.
const uint8_t kProtocolVersion = DDMR_PROTOCOL_VERSION;
const uint8_t kHeaderBytes = 5;
const uint8_t kCrcBytes = 4;
const uint8_t kMaxPayload = 64;
const uint8_t kMaxRawFrame = kHeaderBytes + kMaxPayload + kCrcBytes;  // 73
const uint8_t kMaxEncodedFrame = kMaxRawFrame + 1;                    // COBS: +1 below 254
const uint8_t kMaxWireFrame = kMaxEncodedFrame + 1;                   // + delimiter

struct Frame {
  uint8_t version;
  uint8_t type;
  uint16_t sequence;
  uint8_t length;
  uint8_t payload[kMaxPayload];
};

/// Builds the wire bytes of one frame (with the trailing 0x00) into `out`. Returns their
/// count, or 0 if the payload is too long or `out_cap` < kMaxWireFrame. Real-time safe.
size_t encode_frame(uint8_t type, uint16_t sequence, const uint8_t* payload, uint8_t length,
                    uint8_t* out, size_t out_cap);

/// What feeding one byte produced.
enum DecodeResult {
  kDecodeNone = 0,   ///< inside a frame, or an empty frame between two delimiters
  kDecodeFrame,      ///< frame() holds a valid frame
  kDecodeCobsError,  ///< the bytes between delimiters are not valid COBS
  kDecodeCrcError,   ///< valid COBS, wrong CRC
  kDecodeOversize,   ///< longer than kMaxEncodedFrame before its delimiter
  kDecodeBadLength,  ///< the length field disagrees with the frame size
};

struct DecoderCounters {
  uint32_t frames_ok;
  uint32_t cobs_errors;
  uint32_t crc_errors;
  uint32_t oversize;
  uint32_t bad_length;
};

/// A streaming decoder: feed it bytes in any chunks. Real-time safe (fixed buffers).
class FrameDecoder {
 public:
  FrameDecoder();
  DecodeResult feed(uint8_t byte);
  const Frame& frame() const { return frame_; }
  const DecoderCounters& counters() const { return counters_; }
  /// Forgets a partial frame (e.g. after a reconnect). Counters are kept.
  void reset();

 private:
  DecodeResult finish();

  uint8_t buffer_[kMaxEncodedFrame];
  uint8_t length_;
  bool overflow_;
  Frame frame_;
  DecoderCounters counters_;
};

/// Little-endian field helpers for message payloads.
inline void put_u16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
inline void put_u32(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
  p[2] = static_cast<uint8_t>(v >> 16);
  p[3] = static_cast<uint8_t>(v >> 24);
}
inline uint16_t get_u16(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (static_cast<uint16_t>(p[1]) << 8));
}
inline uint32_t get_u32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}

}  // namespace protocol
}  // namespace ddmr

#endif
