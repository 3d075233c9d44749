# A minimal consumer of the installed CMake package (tests/install/run.sh).
#   cmake -S tests/install/cmake -B dir -DCMAKE_PREFIX_PATH=<prefix> -DEXAMPLE_C=<file.c>
cmake_minimum_required(VERSION 3.13)
project(nspp_consumer C)
find_package(nspp 0.1 REQUIRED)
add_executable(example ${EXAMPLE_C})
set_target_properties(example PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_link_libraries(example PRIVATE nspp::nspp)
