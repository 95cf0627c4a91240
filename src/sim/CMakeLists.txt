# The flight engine, scenarios and what a flight measures.
deconflict_layer(sim USES deconflict_model deconflict_core)
