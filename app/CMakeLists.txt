add_executable(ddmr main.cpp output_claim.cpp sim_command.cpp path_command.cpp run_command.cpp monitor_command.cpp web_monitor.cpp foxglove_monitor.cpp ctl_command.cpp keys_command.cpp tune_command.cpp report_command.cpp report_runner.cpp mcap_output.cpp scenario_overrides.cpp calibrate_command.cpp)
target_link_libraries(ddmr PRIVATE ddmr_config ddmr_sim ddmr_runtime ddmr_telemetry ddmr_web ddmr_foxglove ddmr_tune ddmr_calibration ddmr_recording CLI11::CLI11 ddmr_warnings)
target_compile_definitions(ddmr PRIVATE
  DDMR_SOURCE_REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/report.py"
  DDMR_INSTALLED_REPORT_SCRIPT="${CMAKE_INSTALL_PREFIX}/share/ddmr/report.py")
# One translation unit: every command includes CLI11 (header-only, ~7 s to parse) and most
# the libraries' headers; compiled together they cost one parse instead of seven.
set_target_properties(ddmr PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
