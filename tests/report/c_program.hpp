#pragma once
// Runs C99 headers the report writes: a small program that includes them, reads 3-vectors on
// stdin, passes each through every named function `void f(const double in[3], double out[3])`
// and prints the results, compiled by the system C compiler with warnings as errors.
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "calibration/constants.hpp"
#include "report_test_support.hpp"

namespace helmcal::report::test {

// headers: file name -> text, included in that order (std::map: by name). Returns, per function,
// its output for every input vector; empty when the program did not compile or run.
inline std::vector<std::vector<calibration::Vec3>> run_c_functions(
    const std::map<std::string, std::string>& headers, const std::vector<std::string>& functions,
    const std::vector<calibration::Vec3>& in) {
  TempDir dir("c-program");
  std::string main_c = "#include <stdio.h>\n";
  for (const auto& h : headers) {
    write_text(dir.path() / h.first, h.second);
    main_c += "#include \"" + h.first + "\"\n";
  }
  main_c += "int main(void) {\n  double in[3], out[3];\n"
            "  while (scanf(\"%lf %lf %lf\", &in[0], &in[1], &in[2]) == 3) {\n";
  for (const std::string& f : functions)
    main_c += "    " + f + "(in, out);\n    printf(\"%.17g %.17g %.17g\\n\", out[0], out[1], out[2]);\n";
  main_c += "  }\n  return 0;\n}\n";
  write_text(dir.path() / "main.c", main_c);
  // The object alone first (-c), as a flight build compiles it, then the program that runs it.
  const auto object = test_support::run_shell(
      "cc -std=c99 -Wall -Wextra -pedantic -Werror -O2 -c -o " + quoted(dir.path() / "main.o") +
      " " + quoted(dir.path() / "main.c"));
  EXPECT_EQ(object.exit_code, 0) << object.output;
  const auto link = test_support::run_shell("cc -o " + quoted(dir.path() / "run") + " " +
                                            quoted(dir.path() / "main.o") + " -lm");
  EXPECT_EQ(link.exit_code, 0) << link.output;
  if (object.exit_code != 0 || link.exit_code != 0) return {};
  std::ostringstream input;
  input.precision(17);
  for (const auto& v : in) input << v.x() << " " << v.y() << " " << v.z() << "\n";
  write_text(dir.path() / "in.txt", input.str());
  const auto run =
      test_support::run_shell(quoted(dir.path() / "run") + " < " + quoted(dir.path() / "in.txt"));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  std::vector<std::vector<calibration::Vec3>> out(functions.size());
  std::istringstream output(run.output);
  double x, y, z;
  for (std::size_t line = 0; output >> x >> y >> z; ++line)
    out[line % functions.size()].emplace_back(x, y, z);
  return out;
}

}  // namespace helmcal::report::test
