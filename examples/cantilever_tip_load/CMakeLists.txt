# A downstream project using the installed ancf package: the elastica benchmark S1
# (cantilever under a dead tip force), built against an installed prefix:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/prefix
#   cmake --build build
#   ./build/cantilever_tip_load
cmake_minimum_required(VERSION 3.18)
project(cantilever_tip_load LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(ancf REQUIRED)

add_executable(cantilever_tip_load cantilever_tip_load.cpp)
target_link_libraries(cantilever_tip_load PRIVATE ancf::ancf)
