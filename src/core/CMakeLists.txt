# Closest approach, the alert cone, the ES decision and guidance, the strategy vocabulary.
deconflict_layer(core USES Eigen3::Eigen PRIVATE_USES Boost::headers)
