# libFuzzer targets: build with clang++ (Debian: libclang-rt-14-dev); see scripts/fuzz.sh.
function(bilateral_map_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE bilateral_map::bilateral_map)
  target_compile_options(${name} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

foreach(format off obj ply)
  bilateral_map_fuzzer(fuzz_${format} fuzz_readers.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE BILATERAL_MAP_FUZZ_FORMAT="${format}")
endforeach()
bilateral_map_fuzzer(fuzz_mesh fuzz_mesh.cpp)
add_executable(make_corpus make_corpus.cpp)
