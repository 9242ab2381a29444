#pragma once

// Percentiles of a sample of durations, printed as the benchmarks' table row and as JSON.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace ddmr::bench {

struct Stats {
  std::string name;
  std::size_t count = 0;
  double p50 = 0, p99 = 0, p999 = 0, max = 0;  ///< in the unit of the samples
};

inline Stats stats_of(const std::string& name, std::vector<double> v) {
  Stats s;
  s.name = name;
  s.count = v.size();
  if (v.empty()) {
    return s;
  }
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
    return v[std::min(i, v.size() - 1)];
  };
  s.p50 = at(0.5);
  s.p99 = at(0.99);
  s.p999 = at(0.999);
  s.max = v.back();
  return s;
}

inline void print_header(const char* unit) {
  std::printf("%-44s %10s %10s %10s %10s %10s\n", "benchmark", "p50", "p99", "p99.9", "max",
              "count");
  std::printf("%-44s %10s %10s %10s %10s %10s\n", "", unit, unit, unit, unit, "");
}

inline void print_row(const Stats& s) {
  std::printf("%-44s %10.2f %10.2f %10.2f %10.2f %10zu\n", s.name.c_str(), s.p50, s.p99, s.p999,
              s.max, s.count);
}

inline std::string json_of(const Stats& s, const char* unit) {
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "{\"name\": \"%s\", \"unit\": \"%s\", \"p50\": %.3f, \"p99\": %.3f, \"p999\": %.3f, "
      "\"max\": %.3f, \"count\": %zu}",
      s.name.c_str(), unit, s.p50, s.p99, s.p999, s.max, s.count);
  return buf;
}

inline void write_json(const std::string& path, const std::vector<std::string>& objects) {
  if (path.empty()) {
    return;
  }
  if (std::FILE* f = std::fopen(path.c_str(), "w"); f != nullptr) {
    std::fprintf(f, "[\n");
    for (std::size_t i = 0; i < objects.size(); ++i) {
      std::fprintf(f, "  %s%s\n", objects[i].c_str(), i + 1 < objects.size() ? "," : "");
    }
    std::fprintf(f, "]\n");
    std::fclose(f);
  }
}

}  // namespace ddmr::bench
