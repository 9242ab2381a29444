# ddmr firmware for the Arduino Mega 2560. Needs Debian's gcc-avr, binutils-avr, avr-libc.
#   make -C firmware                 -> build/firmware/ddmr-firmware.{elf,hex}, prints the size
#   make -C firmware PROTOCOL=1      -> a deliberately incompatible image (for tests); the
#                                       default is lib/protocol's kProtocolVersion (2)
#   make -C firmware flash PORT=/dev/ttyACM0   (needs avrdude)
MCU      := atmega2560
F_CPU    := 16000000UL
BAUD     ?= 115200UL
PROTOCOL ?=
OUT      ?= ../build/firmware
NAME     ?= ddmr-firmware
CXX      := avr-g++
OBJCOPY  := avr-objcopy
SIZE     := avr-size

SOURCES  := src/main.cpp src/boot.cpp src/clock.cpp src/uart.cpp src/encoders.cpp src/motors.cpp \
            src/imu.cpp src/link.cpp src/wt61_parser.cpp $(wildcard ../lib/protocol/src/*.cpp)
CXXFLAGS := -mmcu=$(MCU) -DF_CPU=$(F_CPU) -DDDMR_UART_BAUD=$(BAUD) \
            $(if $(PROTOCOL),-DDDMR_PROTOCOL_VERSION=$(PROTOCOL)) -Os -std=gnu++11 -Wall -Wextra -Werror \
            -fno-exceptions -fno-rtti -fno-threadsafe-statics -ffunction-sections \
            -fdata-sections -I../lib/protocol/include -Isrc
LDFLAGS  := -mmcu=$(MCU) -Wl,--gc-sections

all: $(OUT)/$(NAME).hex
	@$(SIZE) --mcu=$(MCU) -C $(OUT)/$(NAME).elf | grep -E 'Program|Data'

$(OUT)/$(NAME).elf: $(SOURCES) $(wildcard src/*.hpp) $(wildcard ../lib/protocol/include/ddmr/protocol/*.hpp)
	@mkdir -p $(OUT)
	$(CXX) $(CXXFLAGS) $(SOURCES) $(LDFLAGS) -o $@

$(OUT)/$(NAME).hex: $(OUT)/$(NAME).elf
	$(OBJCOPY) -O ihex -R .eeprom $< $@

flash: $(OUT)/$(NAME).hex
	avrdude -p $(MCU) -c wiring -P $(PORT) -b 115200 -D -U flash:w:$<:i

clean:
	rm -f $(OUT)/$(NAME).elf $(OUT)/$(NAME).hex

.PHONY: all flash clean
