# aspomdp_sim: the simulated world (truth, noise, the discrete-event trial). Depends on core.
add_library(aspomdp_sim
  domain.cpp
  sensor.cpp
  trial.cpp
  world.cpp)
add_library(aspomdp::sim ALIAS aspomdp_sim)
# -Wno-restrict: GCC 12 false positive on string concatenation (GCC bug 105329).
target_compile_options(aspomdp_sim PRIVATE -Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
target_link_libraries(aspomdp_sim PUBLIC aspomdp::core Boost::headers)
