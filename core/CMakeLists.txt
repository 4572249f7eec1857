include(GNUInstallDirs)

# aspomdp_core: the reasoning library. It knows nothing of the simulator (nothing here may
# include sim/): a real robot links this alone. Its folders are floors of their own:
#   base/    errors, RNG streams, JSON fields, statistics, text -- needs nothing else
#   kb/      the ASP knowledge base: KB files, clingo, the answer-set prior (Eq. 2-5)
#   search/  the room-and-cell search: map, camera, belief (Eq. 6), looks, search policies
#   scene/   the scene POMDP (SP-POMDP, §III-B) and metareasoning about existence (Eq. 8-14)
#   agent/   the robot composed from the above, and the KB as a trial uses it
# kb/ and scene/ know only base/, search/ also scene/ (Eq. 9's existence step); agent/ joins
# them all (tests/check_core_layering.cmake).
set(kb_programs_cpp ${CMAKE_CURRENT_BINARY_DIR}/kb_programs.cpp)
add_custom_command(
  OUTPUT ${kb_programs_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${kb_programs_cpp}
          -DRULES=${CMAKE_CURRENT_SOURCE_DIR}/kb/rules.lp
          -DMULTISHOT=${CMAKE_CURRENT_SOURCE_DIR}/kb/multishot.lp
          -DKERNEL=${PROJECT_SOURCE_DIR}/configs/policy_kernel.json
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_lp.cmake
  DEPENDS kb/rules.lp kb/multishot.lp ${PROJECT_SOURCE_DIR}/configs/policy_kernel.json embed_lp.cmake
  COMMENT "Embedding the ASP knowledge-base programs and the policy kernel")

add_library(aspomdp_core
  base/statistics.cpp
  base/text.cpp
  kb/asp.cpp
  kb/clingo_watch.cpp
  kb/kb_spec.cpp
  kb/program_file.cpp
  kb/knowledge_base.cpp
  kb/answer_cache.cpp
  kb/prior.cpp
  search/belief.cpp
  search/camera.cpp
  search/greedy_policy.cpp
  search/grid_map.cpp
  search/kernel_policy.cpp
  search/lookahead_policy.cpp
  search/looks.cpp
  search/one_step_policy.cpp
  search/pouct_policy.cpp
  search/episode_expectimax.cpp
  search/search_policy.cpp
  scene/beta_quadrature.cpp
  scene/metareasoning.cpp
  scene/scene_pomdp.cpp
  agent/agent.cpp
  agent/kb_prior.cpp
  ${kb_programs_cpp})
add_library(aspomdp::core ALIAS aspomdp_core)
target_compile_features(aspomdp_core PUBLIC cxx_std_20)
target_include_directories(aspomdp_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/aspomdp>)
# No fused multiply-adds, even where -march allows them: they round differently, and results
# must be the same on every machine (metareasoning.cpp's vector clones rely on this too).
target_compile_options(aspomdp_core PRIVATE -ffp-contract=off)
target_link_libraries(aspomdp_core
  PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE clingo::clingo Boost::headers $<BUILD_INTERFACE:aspomdp_warnings>)

# `cmake --install build --prefix P`: the library, its headers (P/include/aspomdp/core/*.hpp,
# included as "core/kb/prior.hpp") and P/lib/cmake/aspomdp for find_package(aspomdp).
set_target_properties(aspomdp_core PROPERTIES EXPORT_NAME core)
install(TARGETS aspomdp_core EXPORT aspomdpTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/aspomdp/core
        FILES_MATCHING PATTERN "*.hpp")
install(EXPORT aspomdpTargets NAMESPACE aspomdp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aspomdp)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/aspomdpConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/aspomdpConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aspomdp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/aspomdpConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/aspomdpConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/aspomdpConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aspomdp)
