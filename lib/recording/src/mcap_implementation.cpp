// The one translation unit that compiles foxglove/mcap's header-only implementation
// (third_party/mcap): every other file includes its declarations only.
#define MCAP_IMPLEMENTATION
#include <mcap/reader.hpp>
#include <mcap/writer.hpp>
