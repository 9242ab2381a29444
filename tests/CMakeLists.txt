find_package(GTest REQUIRED)
include(GoogleTest)

# The directories of the core and rt layers: their tests also run on the arm64 build.
set(DDMR_CORE_TEST_DIRS trajectory kinematics control plant estimation loop sim config rt runtime
                        protocol firmware calibration)

# Labels beside the folder's (docs/testing.md):
#   e2e   a long end-to-end run in wall-clock real time (ddmr run, the emulated or simavr
#         board, DDS peers, a browser): the release pass runs it, scripts/test --quick and the
#         quick preset leave it out.
#   idle  timing-sensitive: it asserts on wall-clock deadlines (overruns, latencies, a
#         simulated board keeping time), so it needs the machine alone: RUN_SERIAL (ctest runs
#         it by itself, the others of the run waiting), and left out of --quick.
# ddmr_gtest_labels(NAME LABEL... [RUN_SERIAL]): adds labels to every test discovered in the
# GoogleTest executable NAME (gtest_discover_tests cannot take a list of labels: its
# PROPERTIES flatten it), from an include file that ctest reads after the discovered list.
set(DDMR_EXTRA_LABELS_FILE ${CMAKE_CURRENT_BINARY_DIR}/ddmr_extra_labels.cmake)
file(WRITE ${DDMR_EXTRA_LABELS_FILE} "# Written by tests/CMakeLists.txt (ddmr_gtest_labels)\n")
function(ddmr_gtest_labels name)
  set(labels ${ARGN})
  set(serial "")
  if("RUN_SERIAL" IN_LIST labels)
    list(REMOVE_ITEM labels RUN_SERIAL)
    set(serial " RUN_SERIAL TRUE")
  endif()
  get_property(dir_labels DIRECTORY PROPERTY DDMR_LABELS_${name})
  list(APPEND dir_labels ${labels})
  file(APPEND ${DDMR_EXTRA_LABELS_FILE}
       "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${dir_labels}\"${serial})\nendif()\n")
endfunction()

# Every test executable reuses one precompiled header: GoogleTest, Eigen and the standard
# library (cmake/ddmr_precompiled_headers.cmake).
if(DDMR_PCH)
  add_library(ddmr_test_pch OBJECT ${CMAKE_BINARY_DIR}/ddmr_pch_anchor.cpp)
  target_link_libraries(ddmr_test_pch PRIVATE GTest::gtest Eigen3::Eigen ddmr_warnings)
  target_precompile_headers(ddmr_test_pch PRIVATE ${DDMR_PCH_STD_HEADERS} <Eigen/Dense>
                            <gtest/gtest.h>)
endif()

# ddmr_add_test(DIR NAME LIBS...): tests/DIR/NAME.cpp, one executable per concept.
function(ddmr_add_test dir name)
  add_executable(${name} ${dir}/${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main ddmr_warnings)
  ddmr_use_pch(${name} ddmr_test_pch)
  gtest_discover_tests(${name} TEST_PREFIX "${dir}." DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${dir}")
  set_property(DIRECTORY PROPERTY DDMR_LABELS_${name} ${dir})
  set_property(GLOBAL APPEND PROPERTY DDMR_UNIT_TESTS ${name})
  if(dir IN_LIST DDMR_CORE_TEST_DIRS)
    set_property(GLOBAL APPEND PROPERTY DDMR_CORE_TESTS ${name})
  endif()
endfunction()

ddmr_add_test(trajectory bernstein_polynomial_test ddmr_trajectory)
ddmr_add_test(trajectory nurbs_basis_test ddmr_trajectory)
ddmr_add_test(trajectory nurbs_curve_test ddmr_trajectory)
ddmr_add_test(trajectory curve_builder_test ddmr_trajectory)
ddmr_add_test(trajectory curve_span_test ddmr_trajectory)
ddmr_add_test(trajectory curve_bounds_test ddmr_trajectory)
ddmr_add_test(trajectory tangent_break_test ddmr_trajectory)
ddmr_add_test(trajectory arc_length_test ddmr_trajectory)
ddmr_add_test(trajectory closest_point_test ddmr_trajectory)
ddmr_add_test(trajectory paper_profile_test ddmr_trajectory)
ddmr_add_test(trajectory turn_in_place_test ddmr_trajectory)
ddmr_add_test(trajectory limited_profile_test ddmr_trajectory)
ddmr_add_test(trajectory reference_table_test ddmr_trajectory)
ddmr_add_test(trajectory work_bounds_test ddmr_trajectory)
ddmr_add_test(text untrusted_text_test ddmr_text)
ddmr_add_test(kinematics diff_drive_test ddmr_kinematics)
ddmr_add_test(kinematics unicycle_test ddmr_kinematics)
ddmr_add_test(kinematics tracking_error_test ddmr_kinematics)
ddmr_add_test(kinematics robot_description_test ddmr_kinematics)
ddmr_add_test(control pid_channel_test ddmr_control)
ddmr_add_test(control variable_pid_controller_test ddmr_control)
ddmr_add_test(control kanayama_controller_test ddmr_control)
ddmr_add_test(control stability_margin_test ddmr_control)
# A throw-away controller registered at run time, loaded, tuned and simulated.
ddmr_add_test(control controller_registry_test ddmr_control ddmr_config ddmr_sim ddmr_tune)
ddmr_add_test(plant realistic_plant_test ddmr_plant)
ddmr_add_test(estimation odometry_estimator_test ddmr_estimation ddmr_plant)
ddmr_add_test(estimation pose_filter_test ddmr_estimation)
ddmr_add_test(estimation dead_reckoning_covariance_test ddmr_estimation)
ddmr_add_test(estimation position_ellipse_test ddmr_estimation)
ddmr_add_test(estimation innovation_monitor_test ddmr_estimation)
ddmr_add_test(estimation filter_consistency_test ddmr_estimation ddmr_plant)
target_sources(pose_filter_test PRIVATE support/rt_probe.cpp)
ddmr_add_test(loop state_predictor_test ddmr_loop)
ddmr_add_test(runlog run_metrics_test ddmr_runlog)
ddmr_add_test(runlog summary_counters_test ddmr_runlog ddmr_trajectory)
ddmr_add_test(runlog step_record_test ddmr_runlog)
ddmr_add_test(sim simulation_test ddmr_sim ddmr_config)
ddmr_add_test(config scenario_loader_test ddmr_config)
ddmr_add_test(scenario scenario_builder_test ddmr_scenario)
ddmr_add_test(scenario discovery_server_test ddmr_scenario)
ddmr_add_test(config edited_config_test ddmr_config)
# ddmr calibrate: the plan, the driver (real-time safe), the fit, and end to end on the plant.
ddmr_add_test(calibration procedure_test ddmr_calibration)
ddmr_add_test(calibration procedure_driver_test ddmr_calibration ${CMAKE_DL_LIBS})
target_sources(procedure_driver_test PRIVATE support/rt_probe.cpp)
ddmr_add_test(calibration geometry_fit_test ddmr_calibration)
ddmr_add_test(calibration true_geometry_test ddmr_calibration)
ddmr_add_test(calibration simulated_calibration_test ddmr_calibration ddmr_sim ddmr_config)
target_compile_definitions(simulated_calibration_test PRIVATE DDMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(simulation_test PRIVATE DDMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(scenario_loader_test PRIVATE DDMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The command line: exit codes and one-line errors.
add_test(NAME app.cli_errors
         COMMAND ${CMAKE_COMMAND} -DDDMR=$<TARGET_FILE:ddmr> -DSRC=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_errors -P ${CMAKE_CURRENT_SOURCE_DIR}/app/cli_errors_test.cmake)
add_test(NAME app.sim_outputs
         COMMAND ${CMAKE_COMMAND} -DDDMR=$<TARGET_FILE:ddmr> -DSRC=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sim_outputs -P ${CMAKE_CURRENT_SOURCE_DIR}/app/sim_outputs_test.cmake)
# Issue 25 item 4: each bad input measured from outside, and the generated set of them.
if(CMAKE_CXX_FLAGS MATCHES "fsanitize=")
  set(DDMR_TESTS_SANITIZED ON)
else()
  set(DDMR_TESTS_SANITIZED OFF)
endif()
add_test(NAME app.bad_inputs
         COMMAND ${CMAKE_COMMAND} -DDDMR=$<TARGET_FILE:ddmr> -DSRC=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/bad_inputs -DSANITIZED=${DDMR_TESTS_SANITIZED}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/app/bad_inputs_test.cmake)
set_tests_properties(app.bad_inputs PROPERTIES TIMEOUT 300 LABELS app)
# Every tenth generated case in the quick pass and the ASan pass; the whole set (1807 cases,
# about 4 min on two cores) in the release pass, which leaves out the sample (label subset: it is
# a part of the whole). Both run two cases at a time (PROCESSORS 2, so that ctest counts them).
add_test(NAME app.bad_inputs_fuzz_sample
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/app/bad_inputs_fuzz.py $<TARGET_FILE:ddmr>
                 ${PROJECT_SOURCE_DIR} --every 10 --jobs 2)
set_tests_properties(app.bad_inputs_fuzz_sample PROPERTIES TIMEOUT 300 PROCESSORS 2)
# The ASan pass runs the sample only: a sanitized Debug ddmr takes several times as long.
if(NOT DDMR_TESTS_SANITIZED)
  set_tests_properties(app.bad_inputs_fuzz_sample PROPERTIES LABELS "app;subset")
  add_test(NAME app.bad_inputs_fuzz
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/app/bad_inputs_fuzz.py
                   $<TARGET_FILE:ddmr> ${PROJECT_SOURCE_DIR} --jobs 2)
  set_tests_properties(app.bad_inputs_fuzz PROPERTIES TIMEOUT 1200 LABELS "app;e2e" COST 160
                                                      PROCESSORS 2)
else()
  set_tests_properties(app.bad_inputs_fuzz_sample PROPERTIES LABELS app)
endif()
# Layering: each library includes only the layers below it.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
                               -P ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.cmake)
# One default per fact: a robot's number is written once, in the constant that names it.
add_test(NAME one_default COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
                                  -P ${CMAKE_CURRENT_SOURCE_DIR}/one_default_test.cmake)
# Functions of one screen (issue 24): no function in lib/, app/ or rt/ over 80 lines; it names
# each one over (FILE:LINE: NAME is N lines). The parser's own check beside it, on a sample
# with the braces of strings, comments, initializers and lambdas.
add_test(NAME house.function_lengths
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/function_lengths.py
                 --source ${PROJECT_SOURCE_DIR} --limit 80 lib app rt)
add_test(NAME house.function_lengths_parser
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/function_lengths.py --self-test)
set_tests_properties(house.function_lengths house.function_lengths_parser PROPERTIES LABELS house)

# Real-time runtime.
ddmr_add_test(rt spsc_queue_test ddmr_rt)
ddmr_add_test(rt latency_histogram_test ddmr_rt)
ddmr_add_test(rt periodic_loop_test ddmr_rt)
ddmr_add_test(rt wake_signal_test ddmr_rt)
ddmr_add_test(rt rt_thread_test ddmr_rt)
ddmr_add_test(rt last_word_test ddmr_rt)
ddmr_add_test(runtime control_cycle_test ddmr_runtime)
ddmr_add_test(runtime loop_counters_test ddmr_runtime)
ddmr_add_test(runtime io_worker_test ddmr_runtime)
ddmr_add_test(runtime operator_gate_test ddmr_runtime)
ddmr_add_test(runtime control_cycle_operator_test ddmr_runtime)
ddmr_add_test(runtime thread_failure_test ddmr_runtime)
ddmr_add_test(runtime command_latency_test ddmr_runtime)
ddmr_add_test(runtime prediction_latency_test ddmr_runtime)
# run_session end to end on the simulated board: a thread that throws never aborts the run.
ddmr_add_test(runtime run_session_test ddmr_runtime ddmr_config)
target_compile_definitions(run_session_test PRIVATE DDMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ddmr_add_test(runtime control_cycle_rt_test ddmr_runtime ddmr_config ddmr_recording ${CMAKE_DL_LIBS})
target_sources(control_cycle_rt_test PRIVATE support/rt_probe.cpp)
target_compile_definitions(control_cycle_rt_test PRIVATE DDMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME app.run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/run_test.sh $<TARGET_FILE:ddmr> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.run PROPERTIES TIMEOUT 120 LABELS "app;e2e" COST 18)
add_test(NAME runtime.prediction_latency_e2e
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/runtime/prediction_latency_e2e_test.sh $<TARGET_FILE:ddmr> ${PROJECT_SOURCE_DIR})
set_tests_properties(runtime.prediction_latency_e2e PROPERTIES TIMEOUT 120 LABELS "runtime;e2e" COST 8)
add_test(NAME app.safe_stop
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/safe_stop_test.sh $<TARGET_FILE:ddmr> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.safe_stop PROPERTIES TIMEOUT 180 LABELS "app;e2e;idle" RUN_SERIAL TRUE)
# What comes from a file or the command line is printed escaped (issue 23), never obeyed.
add_test(NAME app.untrusted_text
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/untrusted_text_test.sh $<TARGET_FILE:ddmr>
                 $<TARGET_FILE:ddmr-telemetry-probe> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.untrusted_text PROPERTIES TIMEOUT 120 LABELS app)
# docs/counters.md against the counters a short `ddmr sim` and `ddmr run` print and write.
add_test(NAME docs.counters
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/counters_doc_test.py
                 $<TARGET_FILE:ddmr> ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.counters PROPERTIES TIMEOUT 120 LABELS app)

# The wire protocol.
ddmr_add_test(protocol crc32_test ddmr_protocol)
ddmr_add_test(protocol cobs_test ddmr_protocol)
ddmr_add_test(protocol frame_test ddmr_protocol)
ddmr_add_test(protocol messages_test ddmr_protocol)
ddmr_add_test(protocol host_session_test ddmr_protocol_host)
# Every link counter moved by its event, the others not (docs/counters.md).
ddmr_add_test(protocol session_counters_test ddmr_protocol_host)
# The fuzz target's corpus, replayed without libFuzzer (scripts/fuzz runs the fuzzer itself).
add_executable(frame_decoder_corpus_replay fuzz/frame_decoder_fuzz.cpp fuzz/corpus_replay_main.cpp)
target_link_libraries(frame_decoder_corpus_replay PRIVATE ddmr_protocol)
add_test(NAME fuzz.frame_decoder_corpus
         COMMAND frame_decoder_corpus_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/frame_decoder)
set_tests_properties(fuzz.frame_decoder_corpus PROPERTIES LABELS protocol)
# The DDS sample targets' corpora (scripts/fuzz): one replay per received type.
foreach(type RobotState LoopStats Event Command)
  string(REGEX REPLACE "([a-z])([A-Z])" "\\1_\\2" snake ${type})
  string(TOLOWER "dds_${snake}" target)
  add_executable(${target}_corpus_replay fuzz/dds_sample_fuzz.cpp fuzz/corpus_replay_main.cpp)
  target_compile_definitions(${target}_corpus_replay PRIVATE DDMR_FUZZ_SAMPLE=${type})
  target_link_libraries(${target}_corpus_replay PRIVATE ddmr_telemetry)
  add_test(NAME fuzz.${target}_corpus
           COMMAND ${target}_corpus_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target})
  set_tests_properties(fuzz.${target}_corpus PROPERTIES LABELS telemetry)
endforeach()

# The firmware's portable parts, on the host.
add_library(ddmr_firmware_portable STATIC ${PROJECT_SOURCE_DIR}/firmware/src/wt61_parser.cpp)
target_include_directories(ddmr_firmware_portable PUBLIC ${PROJECT_SOURCE_DIR}/firmware/src)
ddmr_add_test(firmware wt61_parser_test ddmr_firmware_portable)
ddmr_add_test(firmware quadrature_test ddmr_firmware_portable)
ddmr_add_test(firmware boot_record_test ddmr_firmware_portable ddmr_protocol)
ddmr_add_test(firmware schedule_test ddmr_firmware_portable)
ddmr_add_test(firmware ring_test ddmr_firmware_portable)
# The firmware image itself in simavr (a GPL-3.0 test program in its own folder).
add_subdirectory(${PROJECT_SOURCE_DIR}/firmware/sim ${CMAKE_CURRENT_BINARY_DIR}/firmware-sim)

# Against the emulated Arduino on a pty (ddmr-arduino-emulator, tools/CMakeLists.txt).
add_test(NAME hal.serial_link_pty
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hal/serial_link_pty_test.sh $<TARGET_FILE:ddmr>
                 $<TARGET_FILE:ddmr-arduino-emulator> ${PROJECT_SOURCE_DIR})
set_tests_properties(hal.serial_link_pty PROPERTIES TIMEOUT 240 LABELS "hal;e2e" COST 75)
# The link line's counters against the emulated board's own count (docs/counters.md).
add_test(NAME hal.link_counters_e2e
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hal/link_counters_e2e_test.sh $<TARGET_FILE:ddmr>
                 $<TARGET_FILE:ddmr-arduino-emulator> ${PROJECT_SOURCE_DIR})
set_tests_properties(hal.link_counters_e2e PROPERTIES TIMEOUT 120 LABELS "hal;e2e" COST 5)
# A fatal signal mid-trajectory: the handler's zero command reaches the emulated board.
add_test(NAME hal.last_word
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hal/last_word_test.sh $<TARGET_FILE:ddmr>
                 $<TARGET_FILE:ddmr-arduino-emulator> ${PROJECT_SOURCE_DIR})
set_tests_properties(hal.last_word PROPERTIES TIMEOUT 120 LABELS "hal;e2e" COST 5)
add_test(NAME hal.fault_matrix
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hal/fault_matrix_test.sh $<TARGET_FILE:ddmr>
                 $<TARGET_FILE:ddmr-arduino-emulator> ${PROJECT_SOURCE_DIR})
# Alone: its deadlines (250 ms link loss, command ages at the board) are wall-clock ones.
set_tests_properties(hal.fault_matrix PROPERTIES TIMEOUT 400 LABELS "hal;e2e;idle" RUN_SERIAL TRUE)
ddmr_add_test(hal serial_link_test ddmr_hal)
ddmr_add_test(hal link_counters_test ddmr_hal)
ddmr_add_test(hal link_health_test ddmr_hal)
ddmr_add_test(hal board_clock_map_test ddmr_hal)
ddmr_add_test(hal serial_port_test ddmr_hal)
ddmr_add_test(hal file_holder_test ddmr_hal)
ddmr_add_test(hal_sim simulated_link_test ddmr_hal_sim)
ddmr_add_test(hal_sim simulated_link_counters_test ddmr_hal_sim)
ddmr_add_test(runtime hal_backends_test ddmr_runtime)

# DDS telemetry.
ddmr_add_test(telemetry ros2_cdr_test ddmr_telemetry)
add_executable(ddmr-telemetry-probe tools/telemetry_probe.cpp)
target_link_libraries(ddmr-telemetry-probe PRIVATE ddmr_telemetry CLI11::CLI11)
add_test(NAME telemetry.dds_pubsub
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/telemetry/dds_pubsub_test.sh $<TARGET_FILE:ddmr>
                 $<TARGET_FILE:ddmr-telemetry-probe> ${PROJECT_SOURCE_DIR})
# Alone: it asserts that no 1 kHz cycle overran on its own work (a 1 ms deadline).
set_tests_properties(telemetry.dds_pubsub PROPERTIES TIMEOUT 180 LABELS "telemetry;e2e;idle" RUN_SERIAL TRUE)
add_test(NAME telemetry.operator_commands
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/telemetry/operator_commands_test.sh $<TARGET_FILE:ddmr>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(telemetry.operator_commands PROPERTIES TIMEOUT 240 LABELS "telemetry;e2e" COST 50)
add_test(NAME telemetry.deployment
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/telemetry/deployment_test.sh $<TARGET_FILE:ddmr>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(telemetry.deployment PROPERTIES TIMEOUT 240 LABELS "telemetry;e2e" COST 31)
# The receive boundary (issue 23): a hostile peer on every topic while a robot runs and
# monitors listen; a second robot starts under the flood.
add_executable(ddmr-hostile-peer tools/hostile_peer.cpp)
target_link_libraries(ddmr-hostile-peer PRIVATE ddmr_telemetry CLI11::CLI11)
add_test(NAME telemetry.hostile_peer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/telemetry/hostile_peer_test.sh $<TARGET_FILE:ddmr>
                 $<TARGET_FILE:ddmr-hostile-peer> ${PROJECT_SOURCE_DIR})
set_tests_properties(telemetry.hostile_peer PROPERTIES TIMEOUT 240 LABELS "telemetry;e2e" COST 31)
ddmr_add_test(telemetry sample_check_test ddmr_telemetry)
ddmr_add_test(telemetry peer_identities_test ddmr_telemetry)
# DDS Security (docs/security.md).
ddmr_add_test(security keystore_test ddmr_security ddmr_telemetry)
add_test(NAME security.dds_security
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security/dds_security_test.sh $<TARGET_FILE:ddmr>
                 ${PROJECT_SOURCE_DIR} $<TARGET_FILE:ddmr-hostile-peer>)
set_tests_properties(security.dds_security PROPERTIES TIMEOUT 300 LABELS "security;e2e" COST 55)
# Interoperability with Cyclone DDS (rmw_cyclonedds' DDS): a Cyclone reader, its type generated
# by Cyclone's idlc from ddmr's IDL, reads a secured robot. Built when Debian's cyclonedds-dev
# and cyclonedds-tools are there (scripts/install-deps installs them); the build works without.
find_package(CycloneDDS QUIET)
find_program(DDMR_CYCLONE_IDLC idlc)
if(CycloneDDS_FOUND AND DDMR_CYCLONE_IDLC AND NOT CMAKE_CROSSCOMPILING)
  enable_language(C)
  idlc_generate(TARGET ddmr_cyclone_types FILES ${PROJECT_SOURCE_DIR}/lib/telemetry/idl/ddmr_telemetry.idl)
  add_executable(cyclone_reader security/cyclone_reader.c)
  target_link_libraries(cyclone_reader PRIVATE ddmr_cyclone_types CycloneDDS::ddsc ddmr_warnings)
  add_test(NAME security.cyclone_interop
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security/cyclone_interop_test.sh $<TARGET_FILE:ddmr>
                   $<TARGET_FILE:cyclone_reader> ${PROJECT_SOURCE_DIR})
  set_tests_properties(security.cyclone_interop PROPERTIES TIMEOUT 240 LABELS "security;e2e" COST 22)
else()
  message(STATUS "Cyclone DDS (cyclonedds-dev, cyclonedds-tools) not found: no security.cyclone_interop")
endif()
ddmr_add_test(telemetry topics_test ddmr_telemetry)
ddmr_add_test(telemetry ros2_namespace_test ddmr_telemetry)
ddmr_add_test(telemetry dds_telemetry_test ddmr_telemetry)
ddmr_add_test(recording mcap_file_test ddmr_recording)
ddmr_add_test(recording run_log_channel_test ddmr_recording)
ddmr_add_test(recording mcap_to_csv_test ddmr_recording)
add_test(NAME recording.mcap_readers
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recording/mcap_readers_test.sh $<TARGET_FILE:ddmr>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(recording.mcap_readers PROPERTIES TIMEOUT 240 LABELS "recording;e2e" COST 25)
ddmr_add_test(telemetry wire_enums_test ddmr_telemetry)
# docs/telemetry.md's topics table is the one lib/telemetry's table prints.
add_executable(ddmr-topics-table tools/topics_table.cpp)
target_link_libraries(ddmr-topics-table PRIVATE ddmr_telemetry ddmr_warnings)
add_test(NAME telemetry.topics_doc
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/telemetry/topics_doc_test.sh
                 $<TARGET_FILE:ddmr-topics-table> ${PROJECT_SOURCE_DIR}/docs/telemetry.md)
set_tests_properties(telemetry.topics_doc PROPERTIES LABELS telemetry)
ddmr_add_test(telemetry fleet_roster_test ddmr_telemetry)
ddmr_add_test(telemetry fleet_table_test ddmr_telemetry)
ddmr_add_test(telemetry monitor_lines_test ddmr_telemetry)

# The web view (ddmr monitor --web): its parts, then the page in a real browser (headless
# Debian chromium through chromedriver and python3-selenium, in Debian's /usr/bin/python3)
# against ddmr run.
ddmr_add_test(foxglove channel_spec_test ddmr_foxglove)
ddmr_add_test(foxglove channel_encoder_test ddmr_foxglove)
ddmr_add_test(foxglove schema_texts_test ddmr_foxglove)
target_compile_definitions(schema_texts_test
  PRIVATE DDMR_TELEMETRY_IDL="${PROJECT_SOURCE_DIR}/lib/telemetry/idl/ddmr_telemetry.idl")
# Every channel's schema and CDR read by Foxglove's own parsers (tests/clients, npm ci by
# scripts/install-deps).
find_package(nlohmann_json 3 REQUIRED)
add_executable(ddmr-foxglove-samples tools/foxglove_samples.cpp)
target_link_libraries(ddmr-foxglove-samples PRIVATE ddmr_foxglove nlohmann_json::nlohmann_json
                                                     ddmr_warnings)
find_program(DDMR_NODE node)
if(DDMR_NODE)
  add_test(NAME foxglove.official_decoders
           COMMAND ${DDMR_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/foxglove/official_decoders_test.js
                   $<TARGET_FILE:ddmr-foxglove-samples> ${CMAKE_CURRENT_SOURCE_DIR}/clients)
  set_tests_properties(foxglove.official_decoders PROPERTIES LABELS foxglove TIMEOUT 60)
  # `ddmr monitor --foxglove` read by FoxgloveClient while two `ddmr run`s publish.
  add_test(NAME foxglove.monitor
           COMMAND ${DDMR_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/foxglove/foxglove_monitor_test.js
                   $<TARGET_FILE:ddmr> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/clients
                   ${CMAKE_CURRENT_BINARY_DIR}/foxglove_monitor)
  set_tests_properties(foxglove.monitor PROPERTIES LABELS "foxglove;e2e" TIMEOUT 240 COST 40)
else()
  message(STATUS "node (nodejs) not found: no foxglove.official_decoders")
endif()
ddmr_add_test(web listen_address_test ddmr_web)
ddmr_add_test(web outgoing_queue_test ddmr_web)
ddmr_add_test(web trace_history_test ddmr_web)
ddmr_add_test(web json_messages_test ddmr_web)
ddmr_add_test(web web_server_test ddmr_web)
ddmr_add_test(web same_origin_test ddmr_web)
ddmr_add_test(web foxglove_protocol_test ddmr_web)
ddmr_add_test(web foxglove_queue_test ddmr_web)
ddmr_add_test(web foxglove_server_test ddmr_web)
target_compile_definitions(web_server_test PRIVATE DDMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME web.browser
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/web/web_monitor_test.py
                 --ddmr $<TARGET_FILE:ddmr> --source ${PROJECT_SOURCE_DIR}
                 --out ${CMAKE_CURRENT_BINARY_DIR}/web_monitor)
set_tests_properties(web.browser PROPERTIES TIMEOUT 300 LABELS "web;e2e" COST 42)

# A fleet: 12 robots with simple discovery, 8 through a Discovery Server, one monitor each
# (docs/fleet.md).
add_test(NAME fleet.fleet
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fleet/fleet_test.sh $<TARGET_FILE:ddmr> ${PROJECT_SOURCE_DIR})
# Alone: twelve robots on two cores beside other tests would starve their simulated boards.
set_tests_properties(fleet.fleet PROPERTIES TIMEOUT 300 LABELS "fleet;e2e;idle" RUN_SERIAL TRUE)

# Tuning.
ddmr_add_test(tune tuner_test ddmr_tune ddmr_config)
target_compile_definitions(tuner_test PRIVATE DDMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ddmr_add_test(tune tuned_stability_test ddmr_control ddmr_config)
target_compile_definitions(tuned_stability_test PRIVATE DDMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME app.calibrate
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/calibrate_test.sh $<TARGET_FILE:ddmr> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.calibrate PROPERTIES TIMEOUT 120 LABELS app)
add_test(NAME app.main_job COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/main_job_test.sh $<TARGET_FILE:ddmr> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.main_job PROPERTIES TIMEOUT 120 LABELS app)
add_test(NAME app.report COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/report_test.sh $<TARGET_FILE:ddmr> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.report PROPERTIES TIMEOUT 300 LABELS "app;e2e" COST 46)

# run_session end to end in wall-clock time, for seconds. (ControlCycleRt runs the real loop
# too, but asserts no deadline: it stays in the quick set, for edits of the control cycle.)
ddmr_gtest_labels(run_session_test e2e)

# Build targets for the sanitizer and cross builds, which need the unit tests but not the
# end-to-end tools (emulator, probe, simavr harness) or the benchmarks:
#   unit_tests  the GoogleTest executables the ASan pass runs, and the corpus replays (scripts/test)
#   core_tests  those of the core and rt layers (scripts/test-arm64, under qemu)
get_property(unit_targets GLOBAL PROPERTY DDMR_UNIT_TESTS)
get_property(core_targets GLOBAL PROPERTY DDMR_CORE_TESTS)
# Not in unit_tests: every test of these is outside the asan test preset's filter (the sim
# label; ControlCycleRt, whose probe interposes malloc, which ASan owns), so the ASan tree would
# build them for nothing. ctest lists an executable not built as NAME_NOT_BUILT, which that
# filter leaves out.
list(REMOVE_ITEM unit_targets simulation_test control_cycle_rt_test)
add_custom_target(unit_tests)
add_dependencies(unit_tests frame_decoder_corpus_replay dds_robot_state_corpus_replay
                 dds_loop_stats_corpus_replay dds_event_corpus_replay dds_command_corpus_replay
                 ${unit_targets})
add_custom_target(core_tests)
add_dependencies(core_tests frame_decoder_corpus_replay ${core_targets})

# Read by ctest after every discovered list (gtest_discover_tests appends each as it is
# called), so ddmr_gtest_labels' lines see the test names.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${DDMR_EXTRA_LABELS_FILE})
