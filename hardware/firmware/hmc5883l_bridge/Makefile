# Builds hmc5883l_bridge.ino for an Arduino Uno or Nano (ATmega328P, 16 MHz) with Debian's
# packages only: gcc-avr, avr-libc and arduino-core-avr (the Arduino core and its Wire library).
#   make OUT=../../../build/firmware        -> hmc5883l_bridge.elf, .hex (scripts/firmware.sh)
# The sketch is compiled with -Wall -Wextra -Werror (the core's headers included); the Arduino
# core's own sources are third-party code, compiled as the IDE compiles them, without -Werror.
ARDUINO_DIR ?= /usr/share/arduino/hardware/arduino/avr
OUT ?= build
MCU := atmega328p
F_CPU := 16000000L
NAME := hmc5883l_bridge

CORE := $(ARDUINO_DIR)/cores/arduino
VARIANT := $(ARDUINO_DIR)/variants/standard
WIRE := $(ARDUINO_DIR)/libraries/Wire/src

CC := avr-gcc
CXX := avr-g++
OBJCOPY := avr-objcopy
DEFINES := -mmcu=$(MCU) -DF_CPU=$(F_CPU) -DARDUINO=10807 -DARDUINO_AVR_UNO -DARDUINO_ARCH_AVR
INCLUDES := -I$(CORE) -I$(VARIANT) -I$(WIRE) -I$(WIRE)/utility
COMMON := -Os -g -ffunction-sections -fdata-sections $(DEFINES) $(INCLUDES)
CFLAGS := $(COMMON) -std=gnu11
CXXFLAGS := $(COMMON) -std=gnu++11 -fno-exceptions -fno-threadsafe-statics
SKETCH_FLAGS := -Wall -Wextra -Werror

CORE_SRC := $(wildcard $(CORE)/*.c $(CORE)/*.cpp) $(WIRE)/Wire.cpp $(WIRE)/utility/twi.c
CORE_OBJ := $(patsubst $(ARDUINO_DIR)/%,$(OUT)/arduino/%.o,$(CORE_SRC))

all: $(OUT)/$(NAME).hex

$(OUT)/arduino/%.c.o: $(ARDUINO_DIR)/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@

# Debian's core 1.8.7 uses DECIMAL_DIG (WString.cpp), which gcc-avr 5.4's <float.h> defines for
# C99 only, not for C++: give it the compiler's own value.
$(OUT)/arduino/%.cpp.o: $(ARDUINO_DIR)/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) -DDECIMAL_DIG=__DECIMAL_DIG__ -c $< -o $@

# The IDE's preprocessing of a .ino: C++ with Arduino.h included first.
$(OUT)/$(NAME).ino.o: $(NAME).ino
	@mkdir -p $(OUT)
	$(CXX) $(CXXFLAGS) $(SKETCH_FLAGS) -x c++ -include Arduino.h -c $< -o $@

$(OUT)/libcore.a: $(CORE_OBJ)
	rm -f $@
	avr-gcc-ar rcs $@ $^

$(OUT)/$(NAME).elf: $(OUT)/$(NAME).ino.o $(OUT)/libcore.a
	$(CC) -Os -g -mmcu=$(MCU) -Wl,--gc-sections $^ -o $@ -lm

$(OUT)/$(NAME).hex: $(OUT)/$(NAME).elf
	$(OBJCOPY) -O ihex -R .eeprom $< $@
	avr-size --mcu=$(MCU) -C $< | grep -E 'Program|Data'

clean:
	rm -rf $(OUT)

.PHONY: all clean
