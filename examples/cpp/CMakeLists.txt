# The C++ example through satisfice's CMake package. Install the package first
# (scripts/install-capi.sh PREFIX), then:
#
#   cmake -S examples/cpp -B build -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build
cmake_minimum_required(VERSION 3.16)
project(satisfice_book_search CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(satisfice 0.1 REQUIRED)
add_executable(book_search book_search.cpp)
target_link_libraries(book_search PRIVATE satisfice::satisfice)
