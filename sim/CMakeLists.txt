# aspomdp_sim: the simulated world (truth, noise, the discrete-event trial). Depends on core.
add_library(aspomdp_sim
  domain.cpp
  kb_facts.cpp
  perception.cpp
  sensor.cpp
  trial.cpp
  world.cpp)
add_library(aspomdp::sim ALIAS aspomdp_sim)
target_link_libraries(aspomdp_sim PUBLIC aspomdp::core Boost::headers
                                  PRIVATE $<BUILD_INTERFACE:aspomdp_warnings>)
# Installed beside core (core/CMakeLists.txt): headers as "sim/world.hpp", target aspomdp::sim.
set_target_properties(aspomdp_sim PROPERTIES EXPORT_NAME sim)
install(TARGETS aspomdp_sim EXPORT aspomdpTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/aspomdp/sim
        FILES_MATCHING PATTERN "*.hpp")
