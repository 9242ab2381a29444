#pragma once

// An MCAP file being written (foxglove/mcap's writer, third_party/mcap): indexed, chunked,
// zstd-compressed, with each chunk on disk as soon as it completes. A process killed by any
// signal, SIGKILL included, leaves the magic, the header and every completed chunk: MCAP's
// streaming readers read those without the footer and summary a clean close adds. A chunk
// completes when the next message is `chunk_period_ns` of log time or more after the
// chunk's first one, or would take it over `chunk_bytes` uncompressed: at most that much of
// the end of a killed run is lost. Not real-time safe (it allocates, compresses and calls
// write(2)): for the telemetry thread or `ddmr sim`'s loop, never the control thread.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ddmr::recording {

/// Writing the recording failed: the file cannot be created, or a write failed (a full
/// disk). The text names the file and the cause.
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct McapFileOptions {
  std::int64_t chunk_period_ns = 1'000'000'000;  ///< a chunk spans at most 1 s of log time
  std::uint64_t chunk_bytes = 256 * 1024;        ///< uncompressed
  /// zstd's level: 5 (mcap's Slow) took 8 % off the paper path's recording for 3 ms more a
  /// chunk than mcap's default; 19 (Slowest) 13 % for 100 ms more (docs/recording.md).
  int zstd_level = 5;
  std::string profile;  ///< MCAP's header profile ("" or "ros2")
};

/// A channel's topic, its schema and encodings (MCAP's Schema and Channel records).
struct ChannelSpec {
  std::string topic;
  std::string schema_name;
  std::string schema_encoding;  ///< "omgidl", "ros2msg", "jsonschema"
  std::string schema_text;
  std::string message_encoding;  ///< "cdr", "json"
};

class McapFile {
 public:
  /// Creates (or truncates) `path` and writes the magic and the header, flushed. Throws
  /// RecordingError.
  McapFile(const std::string& path, const McapFileOptions& options);
  ~McapFile();  ///< closes (footer and summary) if close() was not called; never throws
  McapFile(const McapFile&) = delete;
  McapFile& operator=(const McapFile&) = delete;

  /// A channel's id, for write(). Declared before its first message.
  [[nodiscard]] std::uint16_t add_channel(const ChannelSpec& spec);
  /// One message. `log_time_ns` must not decrease. Throws RecordingError on a write error.
  void write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint32_t sequence,
             std::string_view bytes);
  /// Ends the chunk in progress now and flushes it (a recording's natural pause).
  void flush();
  /// The last chunk, the index and the footer. Throws RecordingError on a write error.
  void close();

  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] std::uint64_t messages() const noexcept { return messages_; }
  /// Chunks written so far.
  [[nodiscard]] std::uint64_t chunks() const noexcept { return chunks_; }
  /// Bytes written to the file so far.
  [[nodiscard]] std::uint64_t bytes() const noexcept;

 private:
  struct Impl;
  void check() const;
  std::string path_;
  McapFileOptions options_;
  std::unique_ptr<Impl> impl_;
  std::uint64_t messages_ = 0;
  std::uint64_t chunks_ = 0;
  std::uint64_t chunk_start_ns_ = 0;
  bool chunk_open_ = false;
};

}  // namespace ddmr::recording
