# A project of someone else's that uses the installed libraries: find_package, link, compute the
# paper's Fig. 2 prior (aspomdp::core), and run a trial and a sweep (aspomdp::experiments).
# tests/consumer/check.cmake installs aspomdp and builds this against it.
cmake_minimum_required(VERSION 3.22)
project(aspomdp_consumer LANGUAGES CXX)
find_package(aspomdp 0.1 REQUIRED)
add_executable(fig2_prior fig2_prior.cpp)
target_link_libraries(fig2_prior PRIVATE aspomdp::core)
add_executable(run_trial run_trial.cpp)
target_link_libraries(run_trial PRIVATE aspomdp::experiments)
