floorscan_stage(io DEPS core LIBS ZLIB::ZLIB liblzf::liblzf assimp::assimp)
