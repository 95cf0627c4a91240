# Debian's libgeographiclib-dev ships a find module (FindGeographicLib.cmake) that sets variables and no target; the
# io layer links this target instead, so that the installed package can name it. Used by the build and by
# deconflictConfig.cmake, after find_package(GeographicLib).
if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES IMPORTED_LOCATION "${GeographicLib_LIBRARIES}"
                        INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}")
endif()
