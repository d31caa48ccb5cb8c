floorscan_stage(export DEPS core model render TEST_LIBS ZLIB::ZLIB)
