# The Debian package as a user gets it: built with cpack, unpacked with dpkg -x into a scratch
# root, its helmcal run on the quick-check procedure from another folder (deb_test.sh).
add_test(NAME package.deb_runs_from_a_scratch_root
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(package.deb_runs_from_a_scratch_root PROPERTIES TIMEOUT 120)
