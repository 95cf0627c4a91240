# The fixed-wing point-mass model and the intruders' true motion.
deconflict_layer(model USES deconflict_core)
