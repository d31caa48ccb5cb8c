floorscan_stage(export DEPS core model TEST_LIBS ZLIB::ZLIB)
