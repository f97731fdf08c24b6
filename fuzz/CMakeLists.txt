# libFuzzer harnesses: configure with CC=clang -DVDS_FUZZ=ON (scripts/fuzz.sh does).
foreach(h fuzz_vehicle fuzz_terrain)
  add_executable(${h} ${h}.c)
  target_link_libraries(${h} PRIVATE vds_static)
  target_link_options(${h} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
add_executable(fuzz_cli fuzz_cli.c)
target_link_libraries(fuzz_cli PRIVATE vds_cli)
target_link_options(fuzz_cli PRIVATE -fsanitize=fuzzer,address,undefined)
