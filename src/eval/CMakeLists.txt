# Flying a scenario, the paper run, the comparison, the sweep and its statistics.
deconflict_layer(eval USES deconflict_strategies deconflict_encounters deconflict_sim)
target_compile_definitions(deconflict_eval PRIVATE DECONFLICT_HAVE_TBB=$<BOOL:${DECONFLICT_TBB}>)
if(DECONFLICT_TBB)
  target_link_libraries(deconflict_eval PRIVATE TBB::tbb)
endif()
