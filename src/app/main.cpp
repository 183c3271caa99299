#include "app/entry.hpp"

int main(int argc, char** argv) { return helmcal::app::run_helmcal(argc, argv, HELMCAL_VERSION); }
