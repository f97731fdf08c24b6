cmake_minimum_required(VERSION 3.18)
project(vds VERSION 0.2.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(VDS_WERROR "Treat warnings as errors (CI turns it on)" OFF)
option(VDS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VDS_CORE_ONLY "Build and test only the real-time core (libm alone: no cJSON, GSL, OpenMP)" OFF)
option(VDS_BUILD_TESTS "Build the tests" ON)
option(VDS_BUILD_BENCH "Build the benchmarks" ON)
option(VDS_BUILD_EXAMPLES "Build the example programs (examples/)" ON)
option(VDS_FUZZ "Build the libFuzzer harnesses (clang)" OFF)

set(VDS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
# No contraction of a * b + c into one rounding: the optimizer compares quantities that it
# computes in two places (a bound and its margin), which must round alike; GCC does not contract
# in ISO C mode anyway, clang does by default (docs/optimizer.md, "Bounds that depend on the
# speed").
include(CheckCCompilerFlag)
check_c_compiler_flag(-ffp-contract=off VDS_HAVE_FP_CONTRACT_OFF)
if(VDS_HAVE_FP_CONTRACT_OFF)
  add_compile_options(-ffp-contract=off)
endif()
if(VDS_WERROR)
  list(APPEND VDS_WARNINGS -Werror)
endif()
if(VDS_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(VDS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Two include roots, both installed into <prefix>/include/vds: the core's headers
# (include/core/vds) and the full library's (include/vds). A core source is compiled with the
# core root alone, so it cannot include a header of the layers above it.
set(VDS_CORE_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include/core)
set(VDS_LIB_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# --- real-time core: libm only (docs/architecture.md) ------------------------------------------
set(VDS_CORE_SOURCES src/core/status.c src/core/roots.c src/core/traction.c src/core/model.c
  src/core/vehicle.c src/core/driveline.c
  src/core/optimize/context.c src/core/optimize/speed.c src/core/optimize/kkt.c
  src/core/optimize/skid.c src/core/optimize/problem.c src/core/optimize/optimize.c
  src/core/controller.c src/core/estimator.c)
add_library(vds_core_obj OBJECT ${VDS_CORE_SOURCES})
target_include_directories(vds_core_obj PRIVATE ${VDS_CORE_INCLUDE})
target_compile_options(vds_core_obj PRIVATE ${VDS_WARNINGS})
set_target_properties(vds_core_obj PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(vds_core_static STATIC $<TARGET_OBJECTS:vds_core_obj>)
add_library(vds_core_shared SHARED $<TARGET_OBJECTS:vds_core_obj>)
foreach(t vds_core_static vds_core_shared)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${VDS_CORE_INCLUDE}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PUBLIC m)
  set_target_properties(${t} PROPERTIES OUTPUT_NAME vds-core)
endforeach()
set_target_properties(vds_core_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
  EXPORT_NAME core)
set_target_properties(vds_core_static PROPERTIES EXPORT_NAME core_static)
add_library(vds::core ALIAS vds_core_shared)
add_library(vds::core_static ALIAS vds_core_static)
set(VDS_INSTALL_TARGETS vds_core_static vds_core_shared)

# the vehicle computer's loop (estimator and controller), on the core alone
if(VDS_BUILD_EXAMPLES)
  add_executable(vehicle_computer examples/vehicle_computer.c)
  target_compile_options(vehicle_computer PRIVATE ${VDS_WARNINGS})
  target_link_libraries(vehicle_computer PRIVATE vds_core_static)
endif()

if(NOT VDS_CORE_ONLY)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
  pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
  find_package(OpenMP REQUIRED COMPONENTS C)

  # --- full library: files, analysis, simulation (cJSON, GSL, OpenMP) ---------------------------
  set(VDS_SOURCES src/io/decimal.c src/io/input_file.c src/io/json_strict.c src/io/json_read.c
    src/io/vehicle_file.c src/io/terrain_file.c
    src/analysis/sweep.c src/analysis/paper_reference.c src/analysis/study.c
    src/analysis/fair.c src/analysis/warnings.c src/analysis/study_drive.c
    src/sim/terrain.c src/sim/qs_driveline.c src/sim/simulate.c
    src/sim/drive/tyre.c src/sim/drive/motor.c src/sim/drive/differential.c
    src/sim/drive/plant.c src/sim/drive/course.c src/sim/drive/course_file.c
    src/sim/drive/track.c src/sim/drive/steering.c src/sim/drive/driver.c
    src/sim/drive/drivelines.c src/sim/drive/dl_mechanical.c src/sim/drive/dl_ev.c
    src/sim/drive/dl_vds_oracle.c src/sim/drive/dl_vds.c src/sim/drive/util.c src/sim/drive/setup.c
    src/sim/drive/sim.c src/sim/drive/run.c src/sim/drive/montecarlo.c)
  add_library(vds_obj OBJECT ${VDS_SOURCES})
  target_include_directories(vds_obj PRIVATE ${VDS_LIB_INCLUDE} ${VDS_CORE_INCLUDE})
  target_link_libraries(vds_obj PRIVATE PkgConfig::CJSON PkgConfig::GSL OpenMP::OpenMP_C)
  target_compile_options(vds_obj PRIVATE ${VDS_WARNINGS})
  set_target_properties(vds_obj PROPERTIES POSITION_INDEPENDENT_CODE ON)

  add_library(vds_static STATIC $<TARGET_OBJECTS:vds_obj>)
  add_library(vds_shared SHARED $<TARGET_OBJECTS:vds_obj>)
  target_link_libraries(vds_static PUBLIC vds_core_static
    PRIVATE PkgConfig::CJSON PkgConfig::GSL OpenMP::OpenMP_C)
  target_link_libraries(vds_shared PUBLIC vds_core_shared
    PRIVATE PkgConfig::CJSON PkgConfig::GSL OpenMP::OpenMP_C)
  foreach(t vds_static vds_shared)
    target_include_directories(${t} PUBLIC
      $<BUILD_INTERFACE:${VDS_LIB_INCLUDE}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    set_target_properties(${t} PROPERTIES OUTPUT_NAME vds)
  endforeach()
  set_target_properties(vds_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
    EXPORT_NAME vds)
  set_target_properties(vds_static PROPERTIES EXPORT_NAME vds_static)
  add_library(vds::vds ALIAS vds_shared)
  add_library(vds::vds_static ALIAS vds_static)
  list(APPEND VDS_INSTALL_TARGETS vds_static vds_shared)

  # --- command line ----------------------------------------------------------------------------
  set(VDS_CLI_SOURCES src/cli/dispatch.c src/cli/cli_common.c src/cli/cli_opt.c
    src/cli/cli_out.c src/cli/escape.c src/cli/outputs.c src/cli/outputs_series.c src/cli/outputs_drive.c
    src/cli/cmd_eval.c src/cli/cmd_sweep.c src/cli/cmd_optimize.c src/cli/cmd_simulate.c
    src/cli/cmd_report.c src/cli/report_figures.c src/cli/report_doc.c src/cli/report_md.c
    src/cli/report_html.c src/cli/report_json.c src/cli/report_summary.c src/cli/cmd_drive.c
    src/cli/report_drive_figures.c src/cli/report_drive_doc.c)
  add_library(vds_cli STATIC ${VDS_CLI_SOURCES})
  target_include_directories(vds_cli PRIVATE ${VDS_LIB_INCLUDE} ${VDS_CORE_INCLUDE})
  target_link_libraries(vds_cli PUBLIC vds_static PkgConfig::CJSON PkgConfig::GSL)
  target_compile_options(vds_cli PRIVATE ${VDS_WARNINGS})
  target_compile_definitions(vds_cli PRIVATE VDS_VERSION="${PROJECT_VERSION}")
  add_executable(vds src/cli/main.c)
  target_link_libraries(vds PRIVATE vds_cli)
  target_compile_options(vds PRIVATE ${VDS_WARNINGS})
  # exported as vds::program (vds::vds is the library)
  set_target_properties(vds PROPERTIES EXPORT_NAME program)
  list(APPEND VDS_INSTALL_TARGETS vds)
endif()

# --- install: targets, headers, data, pkg-config and CMake package files -----------------------
install(TARGETS ${VDS_INSTALL_TARGETS} EXPORT vdsTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/core/vds DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
configure_file(cmake/vds-core.pc.in vds-core.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vds-core.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(NOT VDS_CORE_ONLY)
  install(DIRECTORY include/vds DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vds)
  set(VDS_OPENMP_FLAGS "${OpenMP_C_FLAGS}")
  configure_file(cmake/vds.pc.in vds.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vds.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
set(VDS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/vds)
install(EXPORT vdsTargets NAMESPACE vds:: DESTINATION ${VDS_CMAKE_DIR})
set(VDS_CONFIG_CORE_ONLY ${VDS_CORE_ONLY})
configure_package_config_file(cmake/vdsConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/vdsConfig.cmake
  INSTALL_DESTINATION ${VDS_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vdsConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vdsConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/vdsConfigVersion.cmake DESTINATION ${VDS_CMAKE_DIR})

if(VDS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VDS_FUZZ AND NOT VDS_CORE_ONLY)
  add_subdirectory(fuzz)
endif()
if(VDS_BUILD_BENCH AND NOT VDS_CORE_ONLY AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
include(cmake/install_extras.cmake)
