floorscan_stage(eval DEPS core model LIBS nanoflann::nanoflann)
