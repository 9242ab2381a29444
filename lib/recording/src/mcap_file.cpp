#include "ddmr/recording/mcap_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mcap/writer.hpp>

namespace ddmr::recording {
namespace {

/// mcap's IWritable over a stdio file that, unlike its FileWriter, remembers the first
/// failed write or flush (a full disk) instead of ignoring it. McapWriter flushes it after
/// every chunk.
class CheckedFile final : public mcap::IWritable {
 public:
  explicit CheckedFile(const std::string& path) : file_(std::fopen(path.c_str(), "wb")) {
    if (file_ == nullptr) {
      error_ = std::strerror(errno);
    }
  }
  ~CheckedFile() override { end(); }
  CheckedFile(const CheckedFile&) = delete;
  CheckedFile& operator=(const CheckedFile&) = delete;

  void handleWrite(const std::byte* data, std::uint64_t size) override {
    if (file_ != nullptr && std::fwrite(data, 1, size, file_) != size && error_.empty()) {
      error_ = std::strerror(errno);
    }
    size_ += size;
  }
  void flush() override {
    if (file_ != nullptr && std::fflush(file_) != 0 && error_.empty()) {
      error_ = std::strerror(errno);
    }
  }
  void end() override {
    if (file_ != nullptr) {
      if (std::fclose(file_) != 0 && error_.empty()) {
        error_ = std::strerror(errno);
      }
      file_ = nullptr;
    }
  }
  [[nodiscard]] std::uint64_t size() const override { return size_; }
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

 private:
  std::FILE* file_;
  std::uint64_t size_ = 0;
  std::string error_;
};

}  // namespace

struct McapFile::Impl {
  explicit Impl(const std::string& path) : file(path) {}
  CheckedFile file;
  mcap::McapWriter writer;
  bool closed = false;
};

McapFile::McapFile(const std::string& path, const McapFileOptions& options)
    : path_(path), options_(options), impl_(std::make_unique<Impl>(path)) {
  if (!impl_->file.error().empty()) {
    throw RecordingError("cannot write " + path + ": " + impl_->file.error());
  }
  mcap::McapWriterOptions o(options.profile);
  o.compression = mcap::Compression::Zstd;
  o.compressionLevel = options.zstd_level >= 19  ? mcap::CompressionLevel::Slowest
                       : options.zstd_level >= 5 ? mcap::CompressionLevel::Slow
                                                 : mcap::CompressionLevel::Default;
  o.chunkSize = options.chunk_bytes;
  o.library = "ddmr (libmcap " MCAP_LIBRARY_VERSION ")";
  impl_->writer.open(impl_->file, o);
  impl_->file.flush();  // the magic and the header: a file killed before its first chunk
  check();
}

McapFile::~McapFile() {
  try {
    close();
  } catch (const RecordingError&) {
    // Said by close() when it is called; a destructor has no one to tell.
  }
}

void McapFile::check() const {
  if (!impl_->file.error().empty()) {
    throw RecordingError("error writing " + path_ + ": " + impl_->file.error());
  }
}

std::uint16_t McapFile::add_channel(const ChannelSpec& spec) {
  mcap::Schema schema(spec.schema_name, spec.schema_encoding, spec.schema_text);
  impl_->writer.addSchema(schema);
  mcap::Channel channel(spec.topic, spec.message_encoding, schema.id);
  impl_->writer.addChannel(channel);
  return channel.id;
}

void McapFile::write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint32_t sequence,
                     std::string_view bytes) {
  if (chunk_open_ &&
      log_time_ns >= chunk_start_ns_ + static_cast<std::uint64_t>(options_.chunk_period_ns)) {
    flush();
  }
  if (!chunk_open_) {
    chunk_open_ = true;
    chunk_start_ns_ = log_time_ns;
  }
  mcap::Message m;
  m.channelId = channel;
  m.sequence = sequence;
  m.logTime = log_time_ns;
  m.publishTime = log_time_ns;
  m.dataSize = bytes.size();
  m.data = reinterpret_cast<const std::byte*>(bytes.data());
  const std::uint64_t before = impl_->writer.statistics().chunkCount;
  const mcap::Status status = impl_->writer.write(m);
  chunks_ += impl_->writer.statistics().chunkCount - before;  // a chunk over chunk_bytes
  if (!status.ok()) {
    throw RecordingError("error writing " + path_ + ": " + status.message);
  }
  ++messages_;
  check();
}

void McapFile::flush() {
  const std::uint64_t before = impl_->writer.statistics().chunkCount;
  impl_->writer.closeLastChunk();  // writes the chunk and flushes the file
  chunks_ += impl_->writer.statistics().chunkCount - before;
  impl_->file.flush();  // and the chunk's message indexes after it
  chunk_open_ = false;
  check();
}

void McapFile::close() {
  if (impl_->closed) {
    return;
  }
  impl_->closed = true;
  flush();  // the last chunk, counted (the writer's statistics end with it)
  impl_->writer.close();
  impl_->file.end();
  check();
}

std::uint64_t McapFile::bytes() const noexcept {
  return impl_->file.size();
}

}  // namespace ddmr::recording
