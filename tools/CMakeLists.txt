# Tools that come with ddmr but are not the controller. report.py is installed by the top
# CMakeLists.txt. Built with the tests (the hal tests drive the emulator), not by the ASan and
# arm64 passes, which build only `ddmr unit_tests` / `ddmr core_tests`.

# The emulated Arduino: the firmware's protocol on a pty, with the realistic plant behind it
# (the hal tests, scripts/pty-demo, bench/). pty_device.hpp is shared with firmware/sim.
add_executable(ddmr-arduino-emulator arduino-emulator/arduino_emulator.cpp)
target_link_libraries(ddmr-arduino-emulator PRIVATE ddmr_plant ddmr_protocol ddmr_rt CLI11::CLI11
                                                    ddmr_warnings)
