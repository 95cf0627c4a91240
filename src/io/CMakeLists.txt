# Files: scenario and encounter-model YAML, trace CSV, summary JSON, .daa, the outputs of paper, compare and sweep,
# the decision service.
deconflict_layer(io USES deconflict_eval nlohmann_json::nlohmann_json PRIVATE_USES yaml-cpp GeographicLib::GeographicLib)
