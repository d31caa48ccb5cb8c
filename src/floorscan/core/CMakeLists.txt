floorscan_stage(core LIBS Eigen3::Eigen nlohmann_json::nlohmann_json PkgConfig::PNG)
