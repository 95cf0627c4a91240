# The encounter generator of the Monte Carlo sweep (docs/encounters.md).
deconflict_layer(encounters USES deconflict_sim)
