# The Python module `stereoguide` (pybind11 from Debian: pybind11-dev, python3-pybind11).
# In the build tree it is the package build/python/stereoguide (PYTHONPATH=build/python);
# `make install` puts it in the interpreter's dist-packages under the prefix.
set(PYBIND11_FINDPYTHON ON)
# Debian's interpreter (its numpy and pytest), not whichever python3 comes first on PATH.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(package_dir ${PROJECT_BINARY_DIR}/python/stereoguide)
file(GLOB binding_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation (the calls are into the libraries; LTO only slows the link).
pybind11_add_module(sg_python NO_EXTRAS ${binding_srcs})
target_link_libraries(sg_python PRIVATE sg_all sg_warnings)
set_target_properties(sg_python PROPERTIES OUTPUT_NAME _stereoguide
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
# The pure-Python part of the package (and its type stub) beside the extension.
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stereoguide/*)
foreach(f IN LISTS package_files)
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${package_dir}/${name} COPYONLY)
endforeach()

# Debian's layout: /usr → lib/python3/dist-packages; any other prefix → lib/python3.X/dist-packages
# (on Debian's sys.path for /usr/local; for another prefix add it to PYTHONPATH).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(default_python_dir lib/python3/dist-packages)
else()
  set(default_python_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
endif()
set(SG_PYTHON_INSTALL_DIR ${default_python_dir} CACHE STRING "Where make install puts the Python package (relative to the prefix)")
# The installed extension finds the installed libraries wherever the prefix is.
file(RELATIVE_PATH lib_from_package /${SG_PYTHON_INSTALL_DIR}/stereoguide /${CMAKE_INSTALL_LIBDIR})
set_target_properties(sg_python PROPERTIES INSTALL_RPATH "$ORIGIN/${lib_from_package}")
install(TARGETS sg_python LIBRARY DESTINATION ${SG_PYTHON_INSTALL_DIR}/stereoguide)
install(FILES ${package_files} DESTINATION ${SG_PYTHON_INSTALL_DIR}/stereoguide)

if(SG_BUILD_TESTS AND TARGET stereoguide)
  add_test(NAME Python.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(Python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SG_CLI=$<TARGET_FILE:stereoguide>;SG_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 300)
endif()
