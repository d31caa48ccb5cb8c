# floorscan_stage(NAME [DEPS stage...] [LIBS target...])
# One library per folder under src/floorscan/: every *.cpp except *_test.cpp goes into
# floorscan_NAME; every *_test.cpp goes into floorscan_NAME_tests, run by ctest.
function(floorscan_warnings target)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
    if(FLOORSCAN_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
        # GCC 12 reports maybe-uninitialized inside libstdc++ (std::regex, std::function) once
        # the sanitizers instrument it: false positives that -Werror would make a failed build.
        target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
    endif()
endfunction()

# A test binary. Its sources stay at the tree's optimisation: at -O0 the header templates they
# instantiate (Eigen, nanoflann, the standard library) can replace the libraries' -O1 copies at
# link time, and the suite under ASan ran 1.5 times as long (some tests 10-15 times).
function(floorscan_test_target target)
    floorscan_warnings(${target})
endfunction()

function(floorscan_stage name)
    cmake_parse_arguments(S "" "" "DEPS;LIBS;TEST_LIBS" ${ARGN})
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
    list(FILTER sources EXCLUDE REGEX "_test\\.cpp$")
    file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
    set(deps)
    foreach(dep IN LISTS S_DEPS)
        list(APPEND deps floorscan_${dep})
    endforeach()
    set(lib floorscan_${name})
    if(sources)
        add_library(${lib} STATIC ${sources})
        target_include_directories(${lib} PUBLIC ${PROJECT_SOURCE_DIR}/src)
        target_link_libraries(${lib} PUBLIC ${deps} ${S_LIBS})
        floorscan_warnings(${lib})
        if(FLOORSCAN_FUZZ AND name IN_LIST FLOORSCAN_PARSER_STAGES)
            target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
        endif()
    else()
        add_library(${lib} INTERFACE)
        target_include_directories(${lib} INTERFACE ${PROJECT_SOURCE_DIR}/src)
        target_link_libraries(${lib} INTERFACE ${deps} ${S_LIBS})
    endif()
    if(tests AND FLOORSCAN_BUILD_TESTS)
        add_executable(${lib}_tests ${tests})
        target_link_libraries(${lib}_tests PRIVATE ${lib} floorscan_test_support ${S_TEST_LIBS}
                              GTest::gtest_main)
        floorscan_test_target(${lib}_tests)
        gtest_discover_tests(${lib}_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                             DISCOVERY_MODE PRE_TEST PROPERTIES LABELS ${name})
    endif()
endfunction()
