find_package(Threads REQUIRED)
floorscan_stage(io DEPS core LIBS ZLIB::ZLIB liblzf::liblzf Threads::Threads
                pugixml::pugixml assimp::assimp)
