# A program using an installed skelgraph:
#   cmake --install build --prefix /opt/skelgraph
#   cmake -S examples/cpp_consumer -B build-consumer -DCMAKE_PREFIX_PATH=/opt/skelgraph
#   cmake --build build-consumer && build-consumer/skelgraph_consumer
cmake_minimum_required(VERSION 3.20)
project(skelgraph_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(skelgraph 0.1 CONFIG REQUIRED)

add_executable(skelgraph_consumer main.cpp)
target_link_libraries(skelgraph_consumer PRIVATE skelgraph::skelgraph)
