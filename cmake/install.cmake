# `cmake --install build [--prefix P]` (make install PREFIX=P): the public headers, the libraries,
# the CLI, a CMake package (lib/cmake/stereoguide) and a pkg-config file (lib/pkgconfig/stereoguide.pc).
include(CMakePackageConfigHelpers)
set(SG_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/stereoguide)

# Public headers only: include/ holds them; internal headers stay in src/.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/stereoguide
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/generated/include/stereoguide/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/stereoguide)

get_property(sg_modules GLOBAL PROPERTY SG_MODULES)
set(sg_module_targets "")
foreach(m IN LISTS sg_modules)
  list(APPEND sg_module_targets sg_${m})
endforeach()
install(TARGETS ${sg_module_targets} sg_all EXPORT stereoguideTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} NAMELINK_COMPONENT Development
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(SG_BUILD_CLI)
  install(TARGETS stereoguide RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT stereoguideTargets NAMESPACE stereoguide:: DESTINATION ${SG_CMAKE_INSTALL_DIR})

string(REPLACE ";" " " SG_MODULE_LIST "${sg_modules}")
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/stereoguideConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/stereoguideConfig.cmake
                              INSTALL_DESTINATION ${SG_CMAKE_INSTALL_DIR})
# 0.x releases: a request for 0 or 0.1 accepts any 0.y.z at or above it.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/stereoguideConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/stereoguideConfig.cmake
              ${PROJECT_BINARY_DIR}/stereoguideConfigVersion.cmake
        DESTINATION ${SG_CMAKE_INSTALL_DIR})

# pkg-config: libraries highest layer first, so a static link resolves every symbol in one pass.
set(SG_PC_LIBS "")
foreach(m IN LISTS sg_modules)
  get_target_property(type sg_${m} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    set(SG_PC_LIBS "-lstereoguide_${m} ${SG_PC_LIBS}")
  endif()
endforeach()
string(STRIP "${SG_PC_LIBS}" SG_PC_LIBS)
# The prefix is only known at install time (cmake --install --prefix), so the file is written then.
install(CODE "
  set(CMAKE_INSTALL_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  set(CMAKE_INSTALL_LIBDIR \"${CMAKE_INSTALL_LIBDIR}\")
  set(CMAKE_INSTALL_INCLUDEDIR \"${CMAKE_INSTALL_INCLUDEDIR}\")
  set(PROJECT_VERSION \"${PROJECT_VERSION}\")
  set(SG_PC_LIBS \"${SG_PC_LIBS}\")
  configure_file(\"${CMAKE_CURRENT_LIST_DIR}/stereoguide.pc.in\"
                 \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig/stereoguide.pc\" @ONLY)
  message(STATUS \"Installing: \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig/stereoguide.pc\")
")
