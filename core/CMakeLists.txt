include(GNUInstallDirs)

# aspomdp_core: the reasoning library. It knows nothing of the simulator (nothing here may
# include sim/): a real robot links this alone.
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
  agent.cpp
  asp.cpp
  belief.cpp
  camera.cpp
  grid_map.cpp
  kernel_policy.cpp
  lookahead_policy.cpp
  looks.cpp
  pouct_policy.cpp
  search_policy.cpp
  statistics.cpp
  kb_spec.cpp
  metareasoning.cpp
  kb_prior.cpp
  knowledge_base.cpp
  prior.cpp
  scene_pomdp.cpp
  text.cpp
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
# included as "core/prior.hpp") and P/lib/cmake/aspomdp for find_package(aspomdp).
set_target_properties(aspomdp_core PROPERTIES EXPORT_NAME core)
install(TARGETS aspomdp_core EXPORT aspomdpTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/aspomdp/core
        FILES_MATCHING PATTERN "*.hpp" PATTERN "kb" EXCLUDE)
install(EXPORT aspomdpTargets NAMESPACE aspomdp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aspomdp)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/aspomdpConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/aspomdpConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aspomdp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/aspomdpConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/aspomdpConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/aspomdpConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aspomdp)
