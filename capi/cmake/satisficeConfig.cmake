# The CMake package of the satisfice C ABI, installed by scripts/install-capi.sh:
#
#   find_package(satisfice 0.1 REQUIRED)
#   target_link_libraries(app PRIVATE satisfice::satisfice)
#
# satisfice::satisfice is the static library with its headers (satisfice.h for C99,
# satisfice.hpp for C++17) and the system libraries Rust's standard library needs.
include(CMakeFindDependencyMacro)
find_dependency(Threads)
get_filename_component(_satisfice_prefix "${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)
if(NOT TARGET satisfice::satisfice)
  add_library(satisfice::satisfice STATIC IMPORTED)
  set_target_properties(satisfice::satisfice PROPERTIES
    IMPORTED_LOCATION "${_satisfice_prefix}/lib/libsatisfice_c.a"
    INTERFACE_INCLUDE_DIRECTORIES "${_satisfice_prefix}/include"
    INTERFACE_LINK_LIBRARIES "Threads::Threads;${CMAKE_DL_LIBS};m")
endif()
unset(_satisfice_prefix)
