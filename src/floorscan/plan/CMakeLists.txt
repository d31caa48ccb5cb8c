floorscan_stage(plan DEPS core io cloud walls rooms model render export)
