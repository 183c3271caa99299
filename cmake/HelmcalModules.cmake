# Module isolation. Sources keep their include strings ("calibration/x.hpp", "hardware/lab_config.hpp",
# "hardware/sim/world.hpp"), but no target sees the source tree as an include root: each module's
# PUBLIC include folder is a generated folder in the build tree holding only a link named after
# that module, pointing at its source folder. A module therefore sees the headers of the modules it
# links (and their dependencies) and no others: including anything else fails to compile.
#
#   build/include/<target>/<prefix> -> <source folder>

# helmcal_expose(<target> <prefix> <source-dir> [EXCLUDE <entry>...])
# Gives <target> (and whatever links it) "<prefix>/..." includes from <source-dir>. With EXCLUDE
# the prefix is a real folder of links to each entry of <source-dir> but the excluded ones (the
# drivers' "hardware/" without "hardware/sim/", which is a module of its own).
function(helmcal_expose target prefix dir)
  cmake_parse_arguments(PARSE_ARGV 3 arg "" "" "EXCLUDE")
  set(root ${CMAKE_BINARY_DIR}/include/${target})
  file(REMOVE_RECURSE ${root})
  get_filename_component(parent ${root}/${prefix} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  if(arg_EXCLUDE)
    file(MAKE_DIRECTORY ${root}/${prefix})
    # CONFIGURE_DEPENDS: a header added later re-runs this at the next build.
    file(GLOB entries CONFIGURE_DEPENDS LIST_DIRECTORIES true RELATIVE ${dir} ${dir}/*)
    foreach(entry IN LISTS entries)
      if(NOT entry IN_LIST arg_EXCLUDE)
        file(CREATE_LINK ${dir}/${entry} ${root}/${prefix}/${entry} SYMBOLIC)
      endif()
    endforeach()
  else()
    file(CREATE_LINK ${dir} ${root}/${prefix} SYMBOLIC)
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE ${root})
  else()
    target_include_directories(${target} PUBLIC ${root})
  endif()
endfunction()

# helmcal_module(<target> <source-dir>): a static library of the folder's *.cpp (an INTERFACE
# library while the folder has none), exposed as "<folder name>/...". Each module's
# CMakeLists.txt then links what it uses; common is the one module every other one may use.
function(helmcal_module target dir)
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  get_filename_component(prefix ${dir} NAME)
  if(sources)
    add_library(${target} STATIC ${sources})
  else()
    add_library(${target} INTERFACE)
  endif()
  helmcal_expose(${target} ${prefix} ${dir})
endfunction()

# helmcal_link(<target> <libs>...): what a module uses, PUBLIC (INTERFACE while it has no sources).
function(helmcal_link target)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_link_libraries(${target} INTERFACE ${ARGN})
  else()
    target_link_libraries(${target} PUBLIC ${ARGN})
  endif()
endfunction()
