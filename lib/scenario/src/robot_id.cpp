#include "ddmr/scenario/robot_id.hpp"

#include <sstream>

namespace ddmr::scenario {

std::string robot_id_problem(const std::string& id) {
  if (id.empty()) {
    return "must not be empty";
  }
  if (id.size() > kRobotIdMaxBytes) {
    return std::to_string(id.size()) + " characters, at most " + std::to_string(kRobotIdMaxBytes) +
           ": the DDS key (an IDL string) is bounded to 255 bytes in the generated code";
  }
  // Letters, digits, '-', '_', '.': `ddmr monitor` writes the id unquoted into its CSV and
  // its `robot=ID` lines, and a NUL would cut the CDR string (two ids, one key).
  for (std::size_t i = 0; i < id.size(); ++i) {
    const char ch = id[i];
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '-' || ch == '_' || ch == '.';
    if (!ok) {
      std::ostringstream why;
      why << "character ";
      if (ch > ' ' && ch < 0x7f) {
        why << "'" << ch << "'";
      } else {
        why << "0x" << std::hex << static_cast<int>(static_cast<unsigned char>(ch)) << std::dec;
      }
      why << " at " << i << ": only letters, digits, '-', '_' and '.' are allowed";
      return why.str();
    }
  }
  return {};
}

}  // namespace ddmr::scenario
