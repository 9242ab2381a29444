# Cross-compiling for the Raspberry Pi 4 (arm64, Raspberry Pi OS / Debian 12) with Debian's
# g++-aarch64-linux-gnu and the :arm64 -dev packages of Debian multiarch, as
# `scripts/install-deps --arm64` installs them. The binaries run here under
# qemu-aarch64-static (CMAKE_CROSSCOMPILING_EMULATOR: ctest and gtest discovery use it).
# Used by the `arm64` preset and scripts/test-arm64 (docs/raspberry-pi.md).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# Multiarch: headers in /usr/include/aarch64-linux-gnu, libraries and CMake package files in
# /usr/lib/aarch64-linux-gnu, which the cross compiler and find_package search by this name.
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

# yaml-cpp's -dev package is not Multi-Arch: same in bookworm, so it cannot be installed
# beside the amd64 one; install-deps unpacks the arm64 .deb (and its library) here instead.
set(DDMR_ARM64_PREFIX /opt/ddmr-arm64/usr CACHE PATH "Unpacked arm64 packages (yaml-cpp)")
list(APPEND CMAKE_PREFIX_PATH ${DDMR_ARM64_PREFIX})

# Host tools (fastddsgen, make, avr-g++) come from the host; libraries only for arm64.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")

find_program(DDMR_QEMU_AARCH64 qemu-aarch64-static)
if(DDMR_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${DDMR_QEMU_AARCH64})
endif()
