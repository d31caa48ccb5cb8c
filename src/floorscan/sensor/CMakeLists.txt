floorscan_stage(sensor DEPS core depth sim LIBS PkgConfig::CAIRO)
