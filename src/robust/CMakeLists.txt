# es-robust's machinery: intruder tracking, prediction over a set, the candidate search (docs/robust.md).
deconflict_layer(robust USES deconflict_model deconflict_core)
