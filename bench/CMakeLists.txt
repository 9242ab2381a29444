# Latency benchmarks (docs/benchmarks.md). scripts/bench runs them all and writes
# out/bench/*.json; `cmake --build --preset release --target bench` does the same.
find_package(benchmark REQUIRED)
find_package(Boost REQUIRED)

add_executable(bench_loop_latency bench_loop_latency.cpp)
target_link_libraries(bench_loop_latency PRIVATE ddmr_rt CLI11::CLI11)

add_executable(bench_spsc_queue bench_spsc_queue.cpp)
target_link_libraries(bench_spsc_queue PRIVATE ddmr_rt Boost::headers CLI11::CLI11 Threads::Threads)

# The serial HAL's floor: a report and a command through a pty, nothing of ddmr's between.
add_executable(bench_pty_round_trip bench_pty_round_trip.cpp)
target_include_directories(bench_pty_round_trip PRIVATE ${PROJECT_SOURCE_DIR}/tools/arduino-emulator)
target_link_libraries(bench_pty_round_trip PRIVATE ddmr_hal ddmr_protocol ddmr_rt CLI11::CLI11)

add_executable(bench_controller bench_controller.cpp ${PROJECT_SOURCE_DIR}/tests/support/rt_probe.cpp)
target_link_libraries(bench_controller PRIVATE ddmr_config ddmr_sim benchmark::benchmark ${CMAKE_DL_LIBS})
target_compile_definitions(bench_controller PRIVATE DDMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_dds_latency bench_dds_latency.cpp)
target_link_libraries(bench_dds_latency PRIVATE ddmr_telemetry CLI11::CLI11)

add_custom_target(bench
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/bench ${CMAKE_BINARY_DIR}
  DEPENDS bench_loop_latency bench_spsc_queue bench_controller bench_dds_latency
          bench_pty_round_trip ddmr ddmr-arduino-emulator
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  USES_TERMINAL)
