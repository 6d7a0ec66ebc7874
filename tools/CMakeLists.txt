# Shared parsing and I/O for the thin command-line tools.
add_library(pcl_greenseg_tool_common STATIC tool_common.cpp)
target_link_libraries(pcl_greenseg_tool_common PUBLIC pcl_greenseg)
target_compile_options(pcl_greenseg_tool_common PRIVATE ${PCL_GREENSEG_WARNINGS})
target_include_directories(pcl_greenseg_tool_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

function(greenseg_add_tool name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pcl_greenseg_tool_common)
  target_compile_options(${name} PRIVATE ${PCL_GREENSEG_WARNINGS})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

greenseg_add_tool(pcl_greenseg pcl_greenseg.cpp)
