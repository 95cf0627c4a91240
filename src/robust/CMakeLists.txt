# es-robust's machinery: intruder tracking, prediction over a set, the candidate search (docs/robust.md).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(deconflict_robust STATIC ${sources})
target_link_libraries(deconflict_robust PUBLIC deconflict_options deconflict_model deconflict_core)
