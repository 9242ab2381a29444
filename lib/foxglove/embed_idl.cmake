# Writes OUT, a C++ source defining ddmr::foxglove::telemetry_idl() as the bytes of IN (the
# telemetry IDL, the omgidl schema of ddmr's own Foxglove channels). Run at build time
# (lib/CMakeLists.txt): the output is in the build tree, never committed.
file(READ ${IN} hex HEX)
string(LENGTH "${hex}" hex_length)
math(EXPR size "${hex_length} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," bytes "${hex}")
file(WRITE ${OUT} "// Generated from lib/telemetry/idl/ddmr_telemetry.idl by lib/foxglove/embed_idl.cmake. Do not edit.
#include \"ddmr/foxglove/schema_texts.hpp\"

namespace ddmr::foxglove {
namespace {
constexpr char kIdl[] = {${bytes} 0};
}  // namespace

std::string_view telemetry_idl() { return {kIdl, ${size}}; }

}  // namespace ddmr::foxglove
")
