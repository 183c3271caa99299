#pragma once
// The live page, its style and its script, embedded at build time (src/live/CMakeLists.txt
// generates page_assets.cpp from page.html, page.css and page.js).
namespace helmcal::live {

const char* page_html();
const char* page_css();
const char* page_js();

}  // namespace helmcal::live
