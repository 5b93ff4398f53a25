# A program built against the installed peel package:
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<peel's install prefix>
cmake_minimum_required(VERSION 3.20)
project(peel_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(peel REQUIRED)
add_executable(rings rings.cpp)
target_link_libraries(rings PRIVATE peel::engine peel::io)
