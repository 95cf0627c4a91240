# `import deconflict` (docs/python.md): the package deconflict/ (pure Python) around the extension module
# deconflict._deconflict (pybind11), both built into ${CMAKE_BINARY_DIR}/python so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import deconflict"
# works from the build tree, and installed into the interpreter's site-packages by `cmake --install`.

# Debian's interpreter is the one with numpy and pybind11; a pyenv or venv python3 earlier on PATH may have neither.
# The Makefile passes -DPython3_EXECUTABLE=/usr/bin/python3; without it, /usr/bin/python3 is still preferred.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
set(Python3_FIND_UNVERSIONED_NAMES FIRST)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(package_dir ${CMAKE_BINARY_DIR}/python/deconflict)
file(GLOB module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no link-time optimisation of the module (the layers' libraries are not built for it, and GCC's LTO
# wrapper warns on every link) and no stripping.
pybind11_add_module(deconflict_python NO_EXTRAS ${module_sources})
set_target_properties(deconflict_python PROPERTIES OUTPUT_NAME _deconflict LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(deconflict_python PRIVATE deconflict deconflict_options nlohmann_json::nlohmann_json)
target_compile_definitions(deconflict_python PRIVATE DECONFLICT_VERSION="${PROJECT_VERSION}")

# The pure-Python part, copied beside the module whenever it changes.
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/deconflict/*.py)
set(package_copies)
foreach(source ${package_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source}
                     ${package_dir}/${name} DEPENDS ${source} COMMENT "deconflict/${name}")
  list(APPEND package_copies ${package_dir}/${name})
endforeach()
add_custom_target(deconflict_python_package ALL DEPENDS ${package_copies})
# `make python`.
add_custom_target(python DEPENDS deconflict_python deconflict_python_package)

# Installed into the interpreter's site-packages, as a path relative to the install prefix, so that a staged install
# (--prefix, DESTDIR) stays inside its stage. The directory is the one pip installs into (sysconfig's platlib):
# on Debian /usr/local/lib/python3.11/dist-packages, which is on sys.path, where Python3_SITEARCH names Debian's own
# /usr/lib/python3/dist-packages, whose /usr/local twin is not. Its tail lib/pythonX.Y/... is the relative path.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE platlib OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
string(REGEX MATCH "lib(64)?/python[0-9.]*/(site|dist)-packages$" site_packages "${platlib}")
if(NOT site_packages)
  file(RELATIVE_PATH site_packages ${CMAKE_INSTALL_PREFIX} ${Python3_SITEARCH})
endif()
set(DECONFLICT_PYTHON_INSTALL_DIR ${site_packages} CACHE STRING
    "Where `cmake --install` puts the deconflict package, relative to the install prefix")
install(TARGETS deconflict_python LIBRARY DESTINATION ${DECONFLICT_PYTHON_INSTALL_DIR}/deconflict)
install(FILES ${package_sources} DESTINATION ${DECONFLICT_PYTHON_INSTALL_DIR}/deconflict)
