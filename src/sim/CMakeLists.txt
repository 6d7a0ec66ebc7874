# The greenhouse D435 simulator (docs/simulator.md): a library of its own on top of the core.
add_library(pcl_greenseg_sim
  scene_io.cpp terrain.cpp primitive.cpp world.cpp
  greenhouse_builder.cpp solar_scenario.cpp d435_model.cpp
  depth_renderer.cpp trajectory.cpp simulation_writer.cpp
  simulation.cpp)
find_package(Threads REQUIRED)  # frames are written while the next one renders
target_link_libraries(pcl_greenseg_sim PUBLIC pcl_greenseg PRIVATE Threads::Threads)
target_compile_options(pcl_greenseg_sim PRIVATE ${PCL_GREENSEG_WARNINGS})
set_target_properties(pcl_greenseg_sim PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} POSITION_INDEPENDENT_CODE ON)
install(TARGETS pcl_greenseg_sim EXPORT pcl_greensegTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
