add_library(floorscan_test_support INTERFACE)
target_include_directories(floorscan_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(floorscan_test_support INTERFACE
    FLOORSCAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FLOORSCAN_BINARY="$<TARGET_FILE:floorscan>"
    # npm packages used as test oracles, installed here on first use (scripts/npm-oracles.sh)
    FLOORSCAN_NPM_DIR="${PROJECT_BINARY_DIR}/npm")

# End-to-end tests of the floorscan command (tests/*_test.cpp); the real-scan and golden-output
# tests plan whole scans and run apart, labelled "slow" (left out of the sanitizer run).
set(slow_cli_tests ${CMAKE_CURRENT_SOURCE_DIR}/real_scans_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/golden_test.cpp)
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(REMOVE_ITEM cli_tests ${slow_cli_tests})
if(cli_tests)
    add_executable(floorscan_cli_tests ${cli_tests})
    target_link_libraries(floorscan_cli_tests PRIVATE floorscan_test_support floorscan_model
                          floorscan_io GTest::gtest_main)
    add_dependencies(floorscan_cli_tests floorscan)
    floorscan_test_target(floorscan_cli_tests)
    # COST: the longest tests are here; ctest starts them first when it has no timings of its
    # own (a fresh tree), so that no long test runs alone at the end.
    gtest_discover_tests(floorscan_cli_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         DISCOVERY_MODE PRE_TEST PROPERTIES LABELS cli COST 10)
endif()
add_executable(floorscan_slow_cli_tests ${slow_cli_tests})
target_link_libraries(floorscan_slow_cli_tests PRIVATE floorscan_test_support floorscan_model
                      floorscan_io floorscan_eval GTest::gtest_main)
add_dependencies(floorscan_slow_cli_tests floorscan)
floorscan_test_target(floorscan_slow_cli_tests)
gtest_discover_tests(floorscan_slow_cli_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                     DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "slow;cli;real" TIMEOUT 600)

# The layer table and the size limits of ARCHITECTURE.md (scripts/setup-deps.sh --test installs
# Python).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layers COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME sizes COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_sizes.py)
set_tests_properties(layers sizes PROPERTIES LABELS "style")

# Sources as .clang-format has them (skipped without clang-format-14).
add_test(NAME format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(format PROPERTIES SKIP_RETURN_CODE 77 LABELS "style")

# plan.ifc through an independent reader (npm web-ifc, installed into build/npm; skipped without
# npm). "slow": two full plans, left out of the sanitizer run.
add_test(NAME ifc_web_ifc
         COMMAND ${PROJECT_SOURCE_DIR}/tests/ifc/run_web_ifc.sh $<TARGET_FILE:floorscan>
                 ${PROJECT_BINARY_DIR})
set_tests_properties(ifc_web_ifc PROPERTIES SKIP_RETURN_CODE 77 LABELS "slow;ifc" TIMEOUT 900)

# The 3-scene subset of the accuracy benchmark (simulate -> plan -> eval) as a regression guard;
# thresholds in bench/accuracy/thresholds.txt. "slow": left out of the sanitizer run.
add_test(NAME accuracy_regression
         COMMAND ${PROJECT_SOURCE_DIR}/bench/accuracy/regression.sh $<TARGET_FILE:floorscan>)
set_tests_properties(accuracy_regression PROPERTIES LABELS "slow;accuracy" TIMEOUT 900)

# plan.html of the demo and of a two-storey scene in headless Chromium (tests/viewer/); skipped
# without node or chromium (scripts/setup-deps.sh --test installs them).
add_test(NAME viewer_chromium
         COMMAND ${PROJECT_SOURCE_DIR}/tests/viewer/run.sh $<TARGET_FILE:floorscan>)
set_tests_properties(viewer_chromium PROPERTIES SKIP_RETURN_CODE 77 LABELS "slow;viewer"
                     TIMEOUT 900)

# The drawing check on plans made from scans: the demo, every preset, random apartments and the
# README's real scans when ../shared/data is there (bench/drawing/run.sh, BENCHMARKS.md).
add_test(NAME drawing_check
         COMMAND ${PROJECT_SOURCE_DIR}/bench/drawing/run.sh $<TARGET_FILE:floorscan>)
set_tests_properties(drawing_check PROPERTIES LABELS "slow;drawing" TIMEOUT 2400 COST 100
                     ENVIRONMENT "OUT=${CMAKE_BINARY_DIR}/drawing-check;FRESH=1")
