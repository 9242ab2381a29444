# Each bad input gives exit code != 0 and exactly one line on stderr naming the problem.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

include(${SRC}/tests/support/expect_error.cmake)

file(READ ${SRC}/config/paper.yaml paper)

# A bad config: a typo in a key.
string(REPLACE "wheel_speed_max_rad_s:" "wheel_speed_max:" bad "${paper}")
file(WRITE ${WORK}/bad.yaml "${bad}")
expect_error(bad_config 2 "bad.yaml:6:3: robot.wheel_speed_max: unknown key"
               sim --config ${WORK}/bad.yaml)

# A degenerate curve: every point the same.
string(REGEX REPLACE "points:.*profile:" "points: [[1, 1], [1, 1], [1, 1], [1, 1]]\nprofile:" degenerate "${paper}")
file(WRITE ${WORK}/degenerate.yaml "${degenerate}")
expect_error(degenerate_curve 2 "needs at least 4 distinct points, got 1"
               sim --config ${WORK}/degenerate.yaml)

# A missing file.
expect_error(missing_file 2 "cannot open config file" sim --config ${WORK}/nope.yaml)
expect_error(missing_file_path 2 "cannot open config file" path --config ${WORK}/nope.yaml
               --csv ${WORK}/p.csv)

# A bad command line.
execute_process(COMMAND ${DDMR} sim --config ${SRC}/config/paper.yaml --plant marble
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(rc EQUAL 0)
  message(FATAL_ERROR "an unknown --plant was accepted")
endif()

# run.cycle: sensor runs at the board's report rate: a --rate-hz that disagrees is refused.
file(READ ${SRC}/config/sim.yaml sim)
string(REPLACE "\nrun:\n" "\nrun:\n  cycle: sensor\n" sensor "${sim}")
string(REPLACE "report_rate_hz: 200" "report_rate_hz: 100" sensor "${sensor}")
file(WRITE ${WORK}/sensor.yaml "${sensor}")
expect_error(sensor_cycle_rate 2 "--rate-hz 200 must equal hal.simulated.report_rate_hz (100 Hz)"
               run --config ${WORK}/sensor.yaml --rate-hz 200 --no-dds)

# ddmr monitor --web: a bad [ADDR:]PORT is a config error (2); an address that is not this
# host's cannot be listened on (1). Both before any DDS is set up.
expect_error(web_bad_port 2 "--web: bad port in '8o80'" monitor --web 8o80)
expect_error(web_bad_address 2 "--web: bad address in 'robot.local:8080'"
               monitor --web robot.local:8080)
expect_error(web_foreign_address 1 "--web: cannot listen on 192.0.2.1:8080: Cannot assign requested address"
               monitor --web 192.0.2.1:8080)
# --foxglove: the same rules (docs/foxglove.md); --foxglove-origin only with it.
expect_error(foxglove_bad_port 2 "--foxglove: bad port in '87x5'" monitor --foxglove 87x5)
expect_error(foxglove_foreign_address 1
               "--foxglove: cannot listen on 192.0.2.1:8765: Cannot assign requested address"
               monitor --foxglove 192.0.2.1:8765)
expect_error(foxglove_origin_alone 2 "--foxglove-origin requires --foxglove"
               monitor --foxglove-origin https://app.foxglove.dev)
expect_error(foxglove_count 2 "--count excludes --foxglove" monitor --foxglove 0 --count 3)
# --no-rt (a fleet on one host) asks for no real-time set-up; --require-rt demands it.
expect_error(no_rt_require_rt 2 "ddmr run: --no-rt contradicts --require-rt"
               run --config ${SRC}/tests/data/short-run.yaml --no-rt --require-rt --no-dds)
# A Discovery Server cannot be combined with DDS Security (Fast DDS 2.9): refused at load.
string(REPLACE "\nrun:\n" "\ntelemetry:\n  discovery_server: 127.0.0.1:11811\n  security:\n    keystore: keys\n    enclave: pi\nrun:\n" ds_sec "${sim}")
file(WRITE ${WORK}/ds_sec.yaml "${ds_sec}")
expect_error(discovery_server_security 2 "telemetry.discovery_server: Fast DDS 2.9's Discovery Server cannot be combined with DDS Security"
               run --config ${WORK}/ds_sec.yaml)
