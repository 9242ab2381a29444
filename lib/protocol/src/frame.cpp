#include "ddmr/protocol/frame.hpp"

#include <string.h>

#include "ddmr/protocol/cobs.hpp"
#include "ddmr/protocol/crc32.hpp"

namespace ddmr {
namespace protocol {

size_t encode_frame(uint8_t type, uint16_t sequence, const uint8_t* payload, uint8_t length,
                    uint8_t* out, size_t out_cap) {
  if (length > kMaxPayload || out_cap < kMaxWireFrame) {
    return 0;
  }
  uint8_t raw[kMaxRawFrame];
  raw[0] = kProtocolVersion;
  raw[1] = type;
  put_u16(raw + 2, sequence);
  raw[4] = length;
  if (length > 0) {
    memcpy(raw + kHeaderBytes, payload, length);
  }
  const size_t body = static_cast<size_t>(kHeaderBytes) + length;
  put_u32(raw + body, crc32(0, raw, body));
  const size_t encoded = cobs_encode(raw, body + kCrcBytes, out, out_cap - 1);
  if (encoded == 0) {
    return 0;
  }
  out[encoded] = 0;
  return encoded + 1;
}

FrameDecoder::FrameDecoder() : length_(0), overflow_(false) {
  memset(&frame_, 0, sizeof frame_);
  memset(&counters_, 0, sizeof counters_);
}

void FrameDecoder::reset() {
  length_ = 0;
  overflow_ = false;
}

DecodeResult FrameDecoder::feed(uint8_t byte) {
  if (byte != 0) {
    if (length_ < kMaxEncodedFrame) {
      buffer_[length_++] = byte;
    } else {
      overflow_ = true;
    }
    return kDecodeNone;
  }
  return finish();
}

DecodeResult FrameDecoder::finish() {
  const uint8_t length = length_;
  const bool overflow = overflow_;
  reset();
  if (overflow) {
    ++counters_.oversize;
    return kDecodeOversize;
  }
  if (length == 0) {
    return kDecodeNone;
  }
  uint8_t raw[kMaxRawFrame + 1];
  const int n = cobs_decode(buffer_, length, raw, sizeof raw);
  if (n < 0) {
    ++counters_.cobs_errors;
    return kDecodeCobsError;
  }
  const size_t size = static_cast<size_t>(n);
  if (size < static_cast<size_t>(kHeaderBytes) + kCrcBytes || size > kMaxRawFrame) {
    ++counters_.bad_length;
    return kDecodeBadLength;
  }
  const size_t body = size - kCrcBytes;
  if (crc32(0, raw, body) != get_u32(raw + body)) {
    ++counters_.crc_errors;
    return kDecodeCrcError;
  }
  if (static_cast<size_t>(raw[4]) + kHeaderBytes != body) {
    ++counters_.bad_length;
    return kDecodeBadLength;
  }
  frame_.version = raw[0];
  frame_.type = raw[1];
  frame_.sequence = get_u16(raw + 2);
  frame_.length = raw[4];
  memcpy(frame_.payload, raw + kHeaderBytes, frame_.length);
  ++counters_.frames_ok;
  return kDecodeFrame;
}

}  // namespace protocol
}  // namespace ddmr
