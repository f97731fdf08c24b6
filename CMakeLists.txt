cmake_minimum_required(VERSION 3.18)
project(vds VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(VDS_WERROR "Treat warnings as errors" ON)
option(VDS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VDS_BUILD_TESTS "Build the tests" ON)
option(VDS_BUILD_BENCH "Build the benchmarks" ON)
option(VDS_FUZZ "Build the libFuzzer harnesses (clang)" OFF)

set(VDS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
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
find_package(PkgConfig REQUIRED)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)

# --- real-time core: libm only -------------------------------------------------------------
set(VDS_CORE_SOURCES src/core/status.c src/core/traction.c src/core/model.c
  src/core/driveline.c src/core/optimize.c src/core/optimize_skid.c
  src/core/controller.c)
add_library(vds_core_obj OBJECT ${VDS_CORE_SOURCES})
target_include_directories(vds_core_obj PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_options(vds_core_obj PRIVATE ${VDS_WARNINGS})
set_target_properties(vds_core_obj PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(vds_core_static STATIC $<TARGET_OBJECTS:vds_core_obj>)
add_library(vds_core_shared SHARED $<TARGET_OBJECTS:vds_core_obj>)
foreach(t vds_core_static vds_core_shared)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  target_link_libraries(${t} PUBLIC m)
  set_target_properties(${t} PROPERTIES OUTPUT_NAME vds-core)
endforeach()
set_target_properties(vds_core_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

# --- full library: files, analysis (cJSON, GSL) ----------------------------------------------
set(VDS_SOURCES src/io/json_read.c src/io/vehicle_file.c src/io/terrain_file.c
  src/analysis/sweep.c src/sim/terrain.c src/sim/simulate.c)
find_package(OpenMP REQUIRED COMPONENTS C)
add_library(vds_obj OBJECT ${VDS_SOURCES})
target_include_directories(vds_obj PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(vds_obj PUBLIC PkgConfig::CJSON PkgConfig::GSL OpenMP::OpenMP_C)
target_compile_options(vds_obj PRIVATE ${VDS_WARNINGS})
set_target_properties(vds_obj PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(vds_static STATIC $<TARGET_OBJECTS:vds_obj>)
add_library(vds_shared SHARED $<TARGET_OBJECTS:vds_obj>)
target_link_libraries(vds_static PUBLIC vds_core_static PkgConfig::CJSON PkgConfig::GSL OpenMP::OpenMP_C)
target_link_libraries(vds_shared PUBLIC vds_core_shared PkgConfig::CJSON PkgConfig::GSL OpenMP::OpenMP_C)
foreach(t vds_static vds_shared)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  set_target_properties(${t} PROPERTIES OUTPUT_NAME vds)
endforeach()
set_target_properties(vds_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

# --- command line --------------------------------------------------------------------------
set(VDS_CLI_SOURCES src/cli/dispatch.c src/cli/cli_common.c src/cli/outputs.c src/cli/cmd_eval.c
  src/cli/cmd_sweep.c src/cli/cmd_optimize.c src/cli/cmd_simulate.c src/cli/cmd_report.c
  src/cli/report_figures.c)
add_library(vds_cli STATIC ${VDS_CLI_SOURCES})
target_link_libraries(vds_cli PUBLIC vds_static)
target_compile_options(vds_cli PRIVATE ${VDS_WARNINGS})
target_compile_definitions(vds_cli PRIVATE VDS_VERSION="${PROJECT_VERSION}")
add_executable(vds src/cli/main.c)
target_link_libraries(vds PRIVATE vds_cli)
target_compile_options(vds PRIVATE ${VDS_WARNINGS})

# --- install -------------------------------------------------------------------------------
install(TARGETS vds vds_static vds_shared vds_core_static vds_core_shared
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/vds DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vds)
configure_file(cmake/vds-core.pc.in vds-core.pc @ONLY)
configure_file(cmake/vds.pc.in vds.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vds-core.pc ${CMAKE_CURRENT_BINARY_DIR}/vds.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(VDS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VDS_FUZZ)
  add_subdirectory(fuzz)
endif()
if(VDS_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
