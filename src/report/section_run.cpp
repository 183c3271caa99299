// run.json: what ran, on which instruments, and how it ended.
#include <sstream>

#include "common/version.hpp"
#include "report/html_sections.hpp"
#include "report/html_text.hpp"

namespace helmcal::report::html {

std::string run_section(const RunView& v) {
  std::ostringstream h;
  h << "<table class=\"kv\">" << kv_row("run folder", esc(v.run_dir));
  if (v.run) {
    const runfolder::RunFile& r = *v.run;
    h << kv_row("procedure", "<table class=\"kv\">" + kv_row("name", esc(r.procedure.name)) +
                                 kv_row("path", esc(r.procedure.path)) + kv_row("hash", esc(r.procedure.hash)) +
                                 "</table>")
      << kv_row("config", "<table class=\"kv\">" + kv_row("path", esc(r.config.path)) +
                              kv_row("hash", esc(r.config.hash)) + "</table>")
      << kv_row("started", esc(r.started)) << kv_row("ended", esc(r.ended.value_or("")))
      << kv_row("outcome", esc(r.outcome)) << kv_row("reason", esc(r.reason))
      << kv_row("simulated", yes_no(r.simulated)) << kv_row("resumed", yes_no(r.resumed))
      << kv_row("software", esc(r.software.name + " " + r.software.version))
      << kv_row("metadata", "<table class=\"kv\">" + kv_row("name", esc(r.metadata.name)) +
                                kv_row("satellite", esc(r.metadata.satellite)) +
                                kv_row("sensor", esc(r.metadata.sensor)) +
                                kv_row("operator", esc(r.metadata.operator_name)) + "</table>");
    if (!r.instruments.empty()) {
      std::string table = "<table class=\"grid\"><tr><th>role</th><th>device</th><th>identification</th></tr>";
      for (const auto& i : r.instruments) {
        table += "<tr><td>" + esc(i.role) + "</td><td>" + esc(i.device) + "</td><td>" +
                 esc(i.identification.value_or("")) + "</td></tr>";
      }
      h << kv_row("instruments", table + "</table>");
    }
  }
  h << kv_row("report written by", "helmcal " + esc(version())) << "</table>\n";
  return h.str();
}

}  // namespace helmcal::report::html
