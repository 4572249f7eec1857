# aspomdp_sim: the simulated world (truth, noise, the discrete-event trial). Depends on core.
add_library(aspomdp_sim
  domain.cpp
  sensor.cpp
  trial.cpp
  world.cpp)
add_library(aspomdp::sim ALIAS aspomdp_sim)
target_compile_options(aspomdp_sim PRIVATE -Wall -Wextra)
target_link_libraries(aspomdp_sim PUBLIC aspomdp::core Boost::headers)
