# `import aggfit` (python/aggfit_python.cpp): a pybind11 extension over aggfit_app, built for
# Debian's python3 with its NumPy. The build puts it in build/<preset>/python; cmake --install
# in lib/python3/dist-packages (Debian's place for modules of every Python 3).
pybind11_add_module(aggfit_python aggfit_python.cpp)
set_target_properties(aggfit_python PROPERTIES OUTPUT_NAME aggfit
                                               LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_compile_definitions(aggfit_python PRIVATE AGGFIT_VERSION="${PROJECT_VERSION}")
target_link_libraries(aggfit_python PRIVATE aggfit_app aggfit_warnings)
install(TARGETS aggfit_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
