# Benchmarks (configure with -DFLOORSCAN_BENCH=ON; scripts/bench.sh builds and runs them).
# Every subfolder with a CMakeLists.txt is one group; floorscan_benchmark() registers its
# executables under build/<dir>/bench/ and in the `benchmarks` target.
find_package(benchmark REQUIRED)

add_custom_target(benchmarks)

function(floorscan_benchmark name)
    cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${B_SOURCES})
    target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
    floorscan_warnings(${name})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
    add_dependencies(benchmarks ${name})
endfunction()

file(GLOB children LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(child IN LISTS children)
    if(IS_DIRECTORY ${child} AND EXISTS ${child}/CMakeLists.txt)
        add_subdirectory(${child})
    endif()
endforeach()
