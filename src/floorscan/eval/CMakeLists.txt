floorscan_stage(eval DEPS core model)
