floorscan_stage(export DEPS core model)
