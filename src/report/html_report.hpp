#pragma once
// report.html: a self-contained page (inline CSS and SVG, no scripts, no network) with the
// verdict first, then the figures and tables.
#include <string>
#include <utility>
#include <vector>

#include "report/run_view.hpp"

namespace helmcal::report {

struct RenderedReport {
  std::string html;
  // File name under figures/ -> standalone SVG document (with XML prolog).
  std::vector<std::pair<std::string, std::string>> figures;
};

RenderedReport render_report(const RunView& view);

}  // namespace helmcal::report
