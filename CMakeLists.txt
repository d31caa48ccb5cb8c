cmake_minimum_required(VERSION 3.25)
project(floorscan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
endif()

option(FLOORSCAN_BUILD_TESTS "Build the unit and integration tests" ON)
option(FLOORSCAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FLOORSCAN_FUZZ "Also build the libFuzzer targets (clang, with FLOORSCAN_SANITIZE)" OFF)
option(FLOORSCAN_BENCH "Build the benchmarks under bench/" OFF)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(FloorscanStage)
include(FloorscanDeps)

if(FLOORSCAN_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                        -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()
# The fuzz targets share the sanitizer build: one more build of the whole tree would cost more
# than the tests themselves. Only the parsers carry libFuzzer's coverage instrumentation.
if(FLOORSCAN_FUZZ AND NOT (FLOORSCAN_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang"))
    message(FATAL_ERROR "FLOORSCAN_FUZZ needs clang and FLOORSCAN_SANITIZE=ON (make fuzz)")
endif()

if(FLOORSCAN_BUILD_TESTS)
    enable_testing()
    include(GoogleTest)
endif()

# The layers, bottom first (ARCHITECTURE.md); each folder is one CMake target.
set(FLOORSCAN_PARSER_STAGES core io depth)
set(FLOORSCAN_STAGES core io depth model cloud walls rooms sim eval render export plan sensor)
foreach(stage IN LISTS FLOORSCAN_STAGES)
    add_subdirectory(src/floorscan/${stage})
endforeach()

add_subdirectory(apps/floorscan)
if(FLOORSCAN_BUILD_TESTS)
    add_subdirectory(tests)
endif()
if(FLOORSCAN_FUZZ)
    add_subdirectory(fuzz)
endif()
if(FLOORSCAN_BENCH)
    add_subdirectory(bench)
endif()
