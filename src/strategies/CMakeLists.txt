# ES, es-robust, the baselines and the clairvoyant bound behind one interface, and the registry by name.
deconflict_layer(strategies USES deconflict_robust deconflict_sim deconflict_model deconflict_core)
