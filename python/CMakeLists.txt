# Python bindings (issue 21): built when pybind11 and a Python with numpy are found; skipped
# with a message otherwise. Debian's python3 is preferred: python3-numpy installs there.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
if(NOT Python_FOUND)
  message(STATUS "pcl_greenseg: Python bindings skipped (no Python development files: python3-dev)")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pcl_greenseg: Python bindings skipped (pybind11 not found: pybind11-dev)")
  return()
endif()
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE numpy_missing
                OUTPUT_QUIET ERROR_QUIET)
if(numpy_missing)
  message(STATUS "pcl_greenseg: Python bindings skipped (${Python_EXECUTABLE} has no numpy: python3-numpy)")
  return()
endif()
message(STATUS "pcl_greenseg: Python bindings for ${Python_EXECUTABLE}")

pybind11_add_module(pcl_greenseg_python MODULE NO_EXTRAS module.cpp numpy_input.cpp segmentation_result.cpp)
set_target_properties(pcl_greenseg_python PROPERTIES
  OUTPUT_NAME pcl_greenseg
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  INSTALL_RPATH "$ORIGIN/../..")
target_link_libraries(pcl_greenseg_python PRIVATE pcl_greenseg)
target_compile_options(pcl_greenseg_python PRIVATE ${PCL_GREENSEG_WARNINGS})
set(PCL_GREENSEG_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
set(PCL_GREENSEG_PYTHON ${Python_EXECUTABLE} PARENT_SCOPE)
# Next to the library: <prefix>/lib/python3/dist-packages, on Debian's python3 path for /usr.
install(TARGETS pcl_greenseg_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
