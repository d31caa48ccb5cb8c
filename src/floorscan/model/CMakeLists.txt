floorscan_stage(model DEPS core)
