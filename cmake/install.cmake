# `cmake --install`: the aggfit binary, the engine and calibrate libraries with their public
# headers (include/aggfit/{engine,calibrate}/...), an exported CMake package
# (find_package(aggfit) gives aggfit::engine and aggfit::calibrate) and a pkg-config file.
# tests/install/consumer builds against the result (tests/install/install_test.sh).
include(CMakePackageConfigHelpers)

install(TARGETS aggfit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS aggfit_engine aggfit_calibrate EXPORT aggfitTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(layer engine calibrate)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/aggfit/${layer}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()

set(aggfit_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/aggfit)
install(EXPORT aggfitTargets NAMESPACE aggfit:: DESTINATION ${aggfit_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/aggfitConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/aggfitConfig.cmake
                              INSTALL_DESTINATION ${aggfit_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/aggfitConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/aggfitConfig.cmake
              ${PROJECT_BINARY_DIR}/aggfitConfigVersion.cmake
        DESTINATION ${aggfit_cmake_dir})

# pkg-config: the libraries are static, so their dependencies are in Libs and Requires.
if(AGGFIT_WITH_MPI)
  set(AGGFIT_PC_MPI " ompi-cxx")
endif()
# Relocatable: the prefix is found from the .pc file's own place (cmake --install --prefix).
file(RELATIVE_PATH AGGFIT_PC_UP /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(${PROJECT_SOURCE_DIR}/cmake/aggfit.pc.in ${PROJECT_BINARY_DIR}/aggfit.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/aggfit.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
