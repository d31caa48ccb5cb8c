find_package(Threads REQUIRED)
floorscan_stage(io DEPS core LIBS ZLIB::ZLIB liblzf::liblzf Threads::Threads
                pugixml::pugixml)
if(TARGET floorscan_io_tests)
    # npm test oracles (laz-perf) are installed here by scripts/npm-oracles.sh at test time.
    target_compile_definitions(floorscan_io_tests PRIVATE
                               FLOORSCAN_NPM_DIR="${PROJECT_BINARY_DIR}/npm")
endif()
