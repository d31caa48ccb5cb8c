floorscan_stage(depth DEPS core LIBS ZLIB::ZLIB PkgConfig::PNG PkgConfig::LZ4)
