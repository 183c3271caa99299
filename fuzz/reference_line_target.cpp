// Fuzz target: the reference magnetometer's line parser (hardware/serial/reference_magnetometer.hpp)
// for each line format a lab config can describe. The first byte picks the format, the rest is
// one line as the line assembler hands it over (at most LineAssembler::kMaxLineBytes).
#include <regex>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/fuzz_target.hpp"
#include "hardware/serial/line_assembler.hpp"
#include "hardware/serial/reference_magnetometer.hpp"

namespace helmcal::fuzz::reference_line {

hardware::ReferenceConfig config_for(std::uint8_t selector) {
  hardware::ReferenceConfig c;  // the documented default: "R,x,y,z*HH" in nT
  switch (selector % 4) {
    case 0:
      break;
    case 1:  // a fluxgate: whitespace separated, no tag, no checksum
      c.separator = " ";
      c.tag.clear();
      c.field_count = 0;
      c.checksum = false;
      c.fields = {2, 0, 1};
      c.axes.order = {1, 2, 0};
      c.axes.sign = {-1, 1, -1};
      break;
    case 2:  // the regex format, as a lab config would write it
      c.format = "regex";
      c.regex = R"(X=\s*([-+0-9.eE]+)\s+Y=\s*([-+0-9.eE]+)\s+Z=\s*([-+0-9.eE]+)\s*nT)";
      c.checksum = false;
      break;
    default:  // the regex format with checksum and optional groups
      c.format = "regex";
      c.regex = R"(M;(-?\d*\.?\d*);(-?\d*\.?\d*);(-?\d*\.?\d*))";
      break;
  }
  return c;
}

}  // namespace helmcal::fuzz::reference_line

HELMCAL_FUZZ_TARGET(reference_line) {
  if (size < 1) return 0;
  const hardware::ReferenceConfig config = reference_line::config_for(data[0]);
  const std::regex regex(config.format == "regex" ? config.regex : std::string("x"));
  std::string line(as_text(data + 1, size - 1));
  if (line.size() > hardware::LineAssembler::kMaxLineBytes) line.resize(hardware::LineAssembler::kMaxLineBytes);
  try {
    const auto values = hardware::parse_reference_line(config, regex, line);
    if (values && !values->allFinite() && line.find_first_of("nNiI") == std::string::npos)
      unexpected("reference_line", "a non-finite value from a line without nan or inf");
  } catch (const std::exception& e) {
    unexpected("reference_line", e.what());
  }
  return 0;
}
