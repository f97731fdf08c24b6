pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

function(vds_test name)
  add_executable(${name} ${name}.c ${ARGN})
  target_link_libraries(${name} PRIVATE vds_static PkgConfig::CMOCKA m)
  target_compile_options(${name} PRIVATE ${VDS_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    VDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VDS_BINARY="$<TARGET_FILE:vds>")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
endfunction()

vds_test(test_model)
vds_test(test_paper)
vds_test(test_vehicle_file)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
vds_test(test_optimize reference_nlopt.c)
target_link_libraries(test_optimize PRIVATE PkgConfig::NLOPT)
vds_test(test_simulate)
vds_test(test_properties)
vds_test(test_drive_parts)
vds_test(test_drive)
vds_test(test_cli)
add_dependencies(test_cli vds)

if(NOT VDS_SANITIZE)
  add_test(NAME install_and_pkg_config
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
endif()

if(NOT VDS_SANITIZE)
  add_test(NAME core_is_libm_only
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/core_is_libm_only.sh $<TARGET_FILE:vds_core_static>)
endif()
