# aspomdp_sim: the simulated world (truth, noise, the discrete-event trial). Depends on core.
add_library(aspomdp_sim
  domain.cpp
  perception.cpp
  sensor.cpp
  trial.cpp
  world.cpp)
add_library(aspomdp::sim ALIAS aspomdp_sim)
target_link_libraries(aspomdp_sim PUBLIC aspomdp::core Boost::headers PRIVATE aspomdp_warnings)
