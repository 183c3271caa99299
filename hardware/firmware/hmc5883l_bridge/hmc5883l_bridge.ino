// HMC5883L serial bridge for an Arduino Uno or Nano (ATmega328P), with the Wire library.
// Speaks the bridge protocol of docs/protocols.md: one sample a line, "S,<x>,<z>,<y>*HH", raw
// counts in the chip's register order X, Z, Y; commands ID?, GAIN, RATE, AVG, BIAS, STREAM.
//
// Wiring: chip SDA -> A4, SCL -> A5, VCC -> 3.3 V (a GY-271 board has its own regulator and
// level shifting), GND -> GND. The host opens the USB serial port at 115200 8N1; the board resets
// then, so the host asks ID? until it answers.
//
// Build: scripts/firmware.sh (the Makefile beside this file; Debian's gcc-avr, avr-libc and
// arduino-core-avr). Register facts: HMC5883L datasheet (Honeywell, Rev E), pages cited inline.
//
// Clones: a GY-271 board may carry a QMC5883L at 0x0D instead (other registers entirely): the
// sketch names it and refuses ("#ERR CHIP QMC5883L at 0x0D: ..."). A clone at 0x1E whose status
// register never sets RDY gets timed reads at the output rate ("#WARN RDY ...").
#include <Wire.h>

static const uint8_t kAddress = 0x1E;      // 7-bit (datasheet p.10: 0x3C write, 0x3D read)
static const uint8_t kQmcAddress = 0x0D;   // QMC5883L (QST datasheet 1.0, "I2C address")
static const uint8_t kQmcRegChipId = 0x0D; // QMC5883L chip id register, reads 0xFF
static const uint8_t kRegConfigA = 0x00;  // averaging (bits 6-5), rate (4-2), bias mode (1-0)
static const uint8_t kRegConfigB = 0x01;  // gain (bits 7-5)
static const uint8_t kRegMode = 0x02;     // 0 = continuous measurement
static const uint8_t kRegDataX = 0x03;    // X, Z, Y, each MSB first
static const uint8_t kRegStatus = 0x09;   // bit 0: data ready
static const uint8_t kRegIdent = 0x0A;    // 'H', '4', '3'

static const int kGains[8] = {1370, 1090, 820, 660, 440, 390, 330, 230};
static const char* const kRates[7] = {"0.75", "1.5", "3", "7.5", "15", "30", "75"};
// One output period per rate, us (p.12, Table 5): the datasheet's read loop waits this long
// between reads ("Wait about 67 ms (if 15 Hz rate) or monitor status register", p.18). In us, not
// ms: 13 ms instead of 13.33 would read one measurement in forty twice at 75 Hz.
static const uint32_t kPeriodUs[7] = {1333333UL, 666667UL, 333333UL, 133333UL, 66667UL, 33333UL, 13333UL};
// RDY not seen for this many periods: the chip is a clone that never sets it; read by time.
static const uint8_t kReadyMissPeriods = 3;

// The chip's settings as register fields.
static uint8_t averaging_bits = 0;  // 1 sample
static uint8_t rate_bits = 4;       // 15 Hz, the chip's default
static uint8_t bias_bits = 0;       // normal measurement
static uint8_t gain_bits = 1;       // 1090 LSB/Ga
static bool streaming = true;
static bool timed_reads = false;       // RDY never came: read once per period regardless
static unsigned long last_read_us = 0;
// Which chip answered at start-up: an HMC5883L (or a clone of it) at 0x1E, a QMC5883L at 0x0D.
enum Chip { kChipNone, kChipHmc, kChipQmc };
static Chip chip = kChipNone;
// The measurement in progress at a change was (partly) taken with the old settings: drop two.
static uint8_t discard_samples = 1;

static char command_line[32];
static uint8_t command_length = 0;

static bool write_register(uint8_t reg, uint8_t value) {
  Wire.beginTransmission(kAddress);
  Wire.write(reg);
  Wire.write(value);
  return Wire.endTransmission() == 0;
}

static bool read_registers_at(uint8_t address, uint8_t reg, uint8_t* out, uint8_t count) {
  Wire.beginTransmission(address);
  Wire.write(reg);
  if (Wire.endTransmission() != 0) return false;
  if (Wire.requestFrom(address, count) != count) return false;
  for (uint8_t i = 0; i < count; ++i) out[i] = Wire.read();
  return true;
}

static bool read_registers(uint8_t reg, uint8_t* out, uint8_t count) {
  return read_registers_at(kAddress, reg, out, count);
}

static bool answers(uint8_t address) {
  Wire.beginTransmission(address);
  return Wire.endTransmission() == 0;
}

// Which chip is on the bus: an HMC5883L answers at 0x1E; a QMC5883L answers at 0x0D, and its
// register 0x0D reads 0xFF (QMC5883L datasheet, register map).
static Chip find_chip() {
  if (answers(kAddress)) return kChipHmc;
  uint8_t id = 0;
  if (answers(kQmcAddress) && read_registers_at(kQmcAddress, kQmcRegChipId, &id, 1)) return kChipQmc;
  return kChipNone;
}

static const char kQmcError[] =
    "#ERR CHIP QMC5883L at 0x0D: not an HMC5883L (other registers, no self-test); "
    "fit a board with an HMC5883L at 0x1E";
static const char kNoChipError[] = "#ERR I2C no answer from the HMC5883L: check SDA, SCL and power";

static bool apply_settings() {
  const uint8_t config_a = (averaging_bits << 5) | (rate_bits << 2) | bias_bits;
  const bool ok = write_register(kRegConfigA, config_a) && write_register(kRegConfigB, gain_bits << 5) &&
                  write_register(kRegMode, 0x00);
  // The first measurement after a gain change still has the old gain (p.13), and the one under
  // way was (partly) taken with the old settings: drop two.
  discard_samples = 2;
  last_read_us = micros();
  return ok;
}

static void reply(const char* text) { Serial.print(text); Serial.print("\r\n"); }

static void reply2(const char* a, const char* b) {
  Serial.print(a);
  Serial.print(b);
  Serial.print("\r\n");
}

static void reply_applied(const char* what, const char* value) {
  if (!apply_settings()) {
    reply(kNoChipError);
    return;
  }
  Serial.print("#OK ");
  Serial.print(what);
  Serial.print(' ');
  Serial.print(value);
  Serial.print("\r\n");
}

static void upper_case(char* s) {
  for (; *s; ++s) {
    if (*s >= 'a' && *s <= 'z') *s = *s - 'a' + 'A';
  }
}

static void handle_command(char* line) {
  upper_case(line);
  char* argument = strchr(line, ' ');
  if (argument != NULL) {
    *argument = '\0';
    ++argument;
    while (*argument == ' ') ++argument;
  } else {
    argument = line + strlen(line);
  }

  // A QMC5883L cannot be driven as an HMC5883L: every command says so (but STREAM OFF, which the
  // host sends when it closes).
  if (chip == kChipQmc && strcmp(line, "STREAM") != 0) {
    reply(kQmcError);
    return;
  }
  if (strcmp(line, "ID?") == 0) {
    uint8_t id[3];
    if (!read_registers(kRegIdent, id, 3)) {
      reply(kNoChipError);
      return;
    }
    char text[48];
    snprintf(text, sizeof text, "#ID HMC5883L-BRIDGE 1.0 CHIP=%c%c%c", id[0], id[1], id[2]);
    reply(text);
  } else if (strcmp(line, "GAIN") == 0) {
    const int gain = atoi(argument);
    for (uint8_t i = 0; i < 8; ++i) {
      if (kGains[i] == gain) {
        gain_bits = i;
        reply_applied("GAIN", argument);
        return;
      }
    }
    Serial.print("#ERR GAIN ");
    reply2(argument, ": use 1370 1090 820 660 440 390 330 230");
  } else if (strcmp(line, "RATE") == 0) {
    for (uint8_t i = 0; i < 7; ++i) {
      if (strcmp(kRates[i], argument) == 0) {
        rate_bits = i;
        reply_applied("RATE", argument);
        return;
      }
    }
    Serial.print("#ERR RATE ");
    reply2(argument, ": use 0.75 1.5 3 7.5 15 30 75");
  } else if (strcmp(line, "AVG") == 0) {
    const int n = atoi(argument);
    const int8_t bits = n == 1 ? 0 : n == 2 ? 1 : n == 4 ? 2 : n == 8 ? 3 : -1;
    if (bits < 0) {
      Serial.print("#ERR AVG ");
      reply2(argument, ": use 1 2 4 8");
      return;
    }
    averaging_bits = bits;
    reply_applied("AVG", argument);
  } else if (strcmp(line, "BIAS") == 0) {
    if (strcmp(argument, "NORMAL") == 0) bias_bits = 0;
    else if (strcmp(argument, "POS") == 0) bias_bits = 1;
    else if (strcmp(argument, "NEG") == 0) bias_bits = 2;
    else {
      Serial.print("#ERR BIAS ");
      reply2(argument, ": use NORMAL POS NEG");
      return;
    }
    reply_applied("BIAS", argument);
  } else if (strcmp(line, "STREAM") == 0) {
    if (strcmp(argument, "ON") == 0) streaming = true;
    else if (strcmp(argument, "OFF") == 0) streaming = false;
    else {
      Serial.print("#ERR STREAM ");
      reply2(argument, ": use ON OFF");
      return;
    }
    reply2("#OK STREAM ", argument);
  } else if (line[0] != '\0') {
    reply2("#ERR UNKNOWN ", line);
  }
}

static void read_commands() {
  while (Serial.available() > 0) {
    const char c = Serial.read();
    if (c == '\n' || c == '\r') {
      command_line[command_length] = '\0';
      if (command_length > 0) handle_command(command_line);
      command_length = 0;
    } else if (command_length < sizeof command_line - 1) {
      command_line[command_length++] = c;
    }
  }
}

// One sample per output period. RDY (status bit 0, p.16) holds a read back until the data is in;
// when it has not come for kReadyMissPeriods periods the chip is taken for a clone that never
// sets it, and reads go by time alone from then on.
static void send_sample() {
  const unsigned long now = micros();
  const uint32_t period = kPeriodUs[rate_bits];
  if (now - last_read_us < period) return;
  if (!timed_reads) {
    uint8_t status = 0;
    if (!read_registers(kRegStatus, &status, 1)) return;
    if ((status & 0x01) == 0) {
      if (now - last_read_us < period * kReadyMissPeriods) return;
      timed_reads = true;
      reply("#WARN RDY never set: a clone chip? reading once per output period instead");
    }
  }
  // The next period counts from when this one was due, so the reads keep the chip's pace.
  last_read_us = (now - last_read_us < 2 * period) ? last_read_us + period : now;
  uint8_t data[6];
  if (!read_registers(kRegDataX, data, 6)) {  // all six, so the chip unlocks (LOCK, p.16)
    reply("#ERR I2C data read failed: check SDA, SCL and power");
    return;
  }
  if (discard_samples > 0) {
    --discard_samples;
    return;
  }
  const int16_t x = (int16_t)((data[0] << 8) | data[1]);
  const int16_t z = (int16_t)((data[2] << 8) | data[3]);
  const int16_t y = (int16_t)((data[4] << 8) | data[5]);
  char line[40];
  const int n = snprintf(line, sizeof line, "S,%d,%d,%d", x, z, y);
  uint8_t checksum = 0;
  for (int i = 0; i < n; ++i) checksum ^= (uint8_t)line[i];
  snprintf(line + n, sizeof line - n, "*%02X\r\n", checksum);
  Serial.print(line);
}

void setup() {
  Serial.begin(115200);
  Wire.begin();
  Wire.setClock(400000);
  reply("#HELLO HMC5883L-BRIDGE 1.0");
  chip = find_chip();
  if (chip == kChipQmc) {
    reply(kQmcError);
  } else if (!apply_settings()) {
    reply(kNoChipError);
  }
}

void loop() {
  read_commands();
  if (streaming && chip == kChipHmc) send_sample();
}
