# libFuzzer targets: build with clang++ (Debian: libclang-rt-14-dev); see scripts/fuzz.sh.
# Line tables are all a crash report needs (file and line of every frame), at less to compile
# than full debug information.
set(_bm_fuzz_flags -gline-tables-only -O1 -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)

# The library's templates, compiled once with the fuzzers' instrumentation (support/instances.hpp):
# the double ones only, as no fuzzer makes a float mesh (the float unit would be 40 s of build
# for nothing; a float use would fail to link, not pass unseen).
add_library(fuzz_instances STATIC ${PROJECT_SOURCE_DIR}/support/instances_double.cpp)
target_link_libraries(fuzz_instances PUBLIC bilateral_map_support_headers)
target_compile_options(fuzz_instances PRIVATE ${_bm_fuzz_flags})
target_compile_definitions(fuzz_instances PUBLIC BILATERAL_MAP_USE_INSTANCES)

function(bilateral_map_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE fuzz_instances)
  target_compile_options(${name} PRIVATE ${_bm_fuzz_flags})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

# The three readers' targets share one compiled body (8 s of build each when it was theirs);
# each adds only its entry, which names its format.
add_library(fuzz_readers STATIC fuzz_readers.cpp)
target_link_libraries(fuzz_readers PUBLIC fuzz_instances)
target_compile_options(fuzz_readers PRIVATE ${_bm_fuzz_flags})
foreach(format off obj ply)
  bilateral_map_fuzzer(fuzz_${format} fuzz_reader.cpp)
  target_link_libraries(fuzz_${format} PRIVATE fuzz_readers)
  target_compile_definitions(fuzz_${format} PRIVATE BILATERAL_MAP_FUZZ_FORMAT="${format}")
endforeach()
bilateral_map_fuzzer(fuzz_mesh fuzz_mesh.cpp)
bilateral_map_fuzzer(fuzz_files fuzz_files.cpp)
bilateral_map_fuzzer(fuzz_api fuzz_api.cpp)
add_executable(make_corpus make_corpus.cpp)
target_link_libraries(make_corpus PRIVATE fuzz_instances)
target_compile_options(make_corpus PRIVATE ${_bm_fuzz_flags})
target_link_options(make_corpus PRIVATE -fsanitize=address,undefined)
