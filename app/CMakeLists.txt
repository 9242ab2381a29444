add_executable(ddmr main.cpp sim_command.cpp path_command.cpp run_command.cpp monitor_command.cpp tune_command.cpp scenario_overrides.cpp)
target_link_libraries(ddmr PRIVATE ddmr_config ddmr_sim ddmr_runtime ddmr_telemetry ddmr_tune CLI11::CLI11 ddmr_warnings)
