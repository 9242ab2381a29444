# The real-time runtime: the C++ standard library and POSIX only (no Eigen, no ddmr math).
add_library(ddmr_rt STATIC src/latency_histogram.cpp src/periodic_loop.cpp src/rt_thread.cpp
                           src/process_setup.cpp src/monotonic_clock.cpp src/wake_signal.cpp
                           src/last_word.cpp)
target_include_directories(ddmr_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ddmr_rt PUBLIC Threads::Threads PRIVATE ddmr_warnings)
add_library(ddmr::rt ALIAS ddmr_rt)
