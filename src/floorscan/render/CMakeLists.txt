floorscan_stage(render DEPS core model LIBS PkgConfig::CAIRO)
