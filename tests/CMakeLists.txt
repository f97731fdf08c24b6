find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# A cmocka test program linked against `lib` (vds_core_static or vds_static).
function(vds_test_with lib name)
  add_executable(${name} ${name}.c ${ARGN})
  target_link_libraries(${name} PRIVATE ${lib} PkgConfig::CMOCKA m)
  target_compile_options(${name} PRIVATE ${VDS_WARNINGS})
  target_compile_definitions(${name} PRIVATE VDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
endfunction()

# --- the real-time core alone (also with VDS_CORE_ONLY=ON) ------------------------------------
vds_test_with(vds_core_static test_core)
vds_test_with(vds_core_static test_estimator)
if(TARGET vehicle_computer) # the example runs 8 s and its mu estimates reach 0.42-0.47 (true 0.45)
  add_test(NAME example_vehicle_computer COMMAND vehicle_computer 8)
  set(mu_ " 0[.]4[2-7][0-9][?]?")
  set_tests_properties(example_vehicle_computer PROPERTIES PASS_REGULAR_EXPRESSION
    "t  8[.]00 s  V [0-9.]+ m/s  mu${mu_}${mu_}${mu_}${mu_}  omega[^\n]*\ncontrol steps: 800, held: 0")
endif()
if(NOT VDS_SANITIZE)
  add_test(NAME core_is_libm_only
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/core_is_libm_only.sh $<TARGET_FILE:vds_core_static>)
endif()
if(VDS_CORE_ONLY)
  return()
endif()

# --- the full library and the program --------------------------------------------------------
function(vds_test name)
  vds_test_with(vds_static ${name} ${ARGN})
  target_compile_definitions(${name} PRIVATE VDS_BINARY="$<TARGET_FILE:vds>")
endfunction()

vds_test(test_model)
vds_test(test_paper)
vds_test(test_study)
vds_test(test_study_drive)
vds_test(test_fair)
vds_test(test_vehicle_file)
vds_test(test_readers_hostile)
vds_test(test_readers_ranges)
target_link_libraries(test_readers_ranges PRIVATE PkgConfig::CJSON)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
vds_test(test_optimize reference_nlopt.c)
target_link_libraries(test_optimize PRIVATE PkgConfig::NLOPT)
vds_test(test_simulate)
vds_test(test_regression)
vds_test(test_properties)
vds_test(test_drive_parts)
vds_test(test_drive)
vds_test(test_drive_vds)
vds_test(test_cli)
vds_test(test_drive_cli)
add_dependencies(test_drive_cli vds)
add_dependencies(test_cli vds)
vds_test(test_writers)
target_link_libraries(test_writers PRIVATE vds_cli)
target_include_directories(test_writers PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
vds_test(test_cli_output)
target_link_libraries(test_cli_output PRIVATE vds_cli)
target_include_directories(test_cli_output PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
add_dependencies(test_cli_output vds)

if(NOT VDS_SANITIZE)
  add_test(NAME install_and_pkg_config
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
endif()

# examples/slurm run as Slurm would run each array task, without a cluster (scripts/slurm_test.sh
# runs them on a real one)
add_test(NAME slurm_example_scripts
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_example_test.sh $<TARGET_FILE:vds> ${PROJECT_SOURCE_DIR})

# every option of vds --help and vds CMD --help is documented under its command in man/vds.1
add_test(NAME layers_point_down
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.sh ${PROJECT_SOURCE_DIR})
add_test(NAME man_page_matches_help
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/man_page_test.sh $<TARGET_FILE:vds> ${PROJECT_SOURCE_DIR}/man/vds.1)
