#pragma once
// report.css, embedded at build time (src/report/CMakeLists.txt generates report_css.cpp).
namespace helmcal::report {

const char* report_css();

}  // namespace helmcal::report
