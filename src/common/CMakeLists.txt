# Foundations every other module may use: errors and exit codes, YAML and CSV readers, durable
# files, the clock, signal handling, the version. Depends on no other helmcal module.
helmcal_module(helmcal_common ${CMAKE_CURRENT_SOURCE_DIR})
helmcal_link(helmcal_common yaml-cpp fmt::fmt Threads::Threads)
