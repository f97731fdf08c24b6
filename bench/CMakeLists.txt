pkg_check_modules(NLOPT_BENCH IMPORTED_TARGET nlopt)
if(NLOPT_BENCH_FOUND)
  add_executable(bench_optimize bench_optimize.c ../tests/reference_nlopt.c)
  target_link_libraries(bench_optimize PRIVATE vds_static PkgConfig::NLOPT_BENCH m)
  target_compile_options(bench_optimize PRIVATE ${VDS_WARNINGS} -O2)
endif()

add_executable(bench_simulate bench_simulate.c)
target_link_libraries(bench_simulate PRIVATE vds_static m)
target_compile_options(bench_simulate PRIVATE ${VDS_WARNINGS} -O2)

add_executable(bench_drive bench_drive.c)
target_link_libraries(bench_drive PRIVATE vds_static m)
target_compile_options(bench_drive PRIVATE ${VDS_WARNINGS} -O2)

add_executable(bench_control bench_control.c)
target_link_libraries(bench_control PRIVATE vds_static m)
target_compile_options(bench_control PRIVATE ${VDS_WARNINGS} -O2)
target_compile_definitions(bench_control PRIVATE VDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
