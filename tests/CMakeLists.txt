include(doctest)

# The test files compile as two units (a unity build: the files share no names), each parsing
# the header and doctest once; the groups are of about equal cost (g++ -O2, seconds alone:
# types 14, bad_inputs 10.5, mesh 7, descriptor 5.5, fuzz_regressions 5, oriented 4.5, retrieval
# 4, io 4, matching 3.5, dense 3.5, graphs 3.5, geodesics 3, partial 3, reproducible 2.5,
# single_include 1.5), so two cores finish them together. main.cpp (doctest's main) and
# second_unit.cpp (the header in a second unit, which a missing `inline` would break) stay units
# of their own.
set(_bm_tests_geometry test_types.cpp test_mesh.cpp test_geodesics.cpp test_graphs.cpp test_partial.cpp
    test_io.cpp test_single_include.cpp test_consistent.cpp test_match.cpp test_spectral.cpp)
set(_bm_tests_pipeline test_bad_inputs.cpp test_descriptor.cpp test_oriented.cpp test_matching.cpp
    test_fuzz_regressions.cpp test_reproducible.cpp test_retrieval.cpp test_dense.cpp)
add_executable(bilateral_map_tests main.cpp second_unit.cpp ${_bm_tests_geometry} ${_bm_tests_pipeline})
target_link_libraries(bilateral_map_tests PRIVATE bilateral_map_support bilateral_map_warnings
                      bilateral_map_proxy doctest::doctest)
set_target_properties(bilateral_map_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
set_source_files_properties(${_bm_tests_geometry} PROPERTIES UNITY_GROUP geometry)
set_source_files_properties(${_bm_tests_pipeline} PROPERTIES UNITY_GROUP pipeline)
target_compile_definitions(bilateral_map_tests PRIVATE BILATERAL_MAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
doctest_discover_tests(bilateral_map_tests)

add_executable(bilateral_map_tests_no_exceptions no_exceptions.cpp)
if(BILATERAL_MAP_NO_EXCEPTIONS)  # then the instances, too, are compiled without exceptions
  target_link_libraries(bilateral_map_tests_no_exceptions PRIVATE bilateral_map_support)
else()
  target_link_libraries(bilateral_map_tests_no_exceptions PRIVATE bilateral_map_support_headers)
endif()
target_link_libraries(bilateral_map_tests_no_exceptions PRIVATE bilateral_map_warnings doctest::doctest)
target_compile_options(bilateral_map_tests_no_exceptions PRIVATE -fno-exceptions -fno-rtti)
add_test(NAME no_exceptions COMMAND bilateral_map_tests_no_exceptions)

# Without exceptions, a Result read while it holds an error aborts with its message.
add_executable(result_abort result_abort.cpp)
target_link_libraries(result_abort PRIVATE bilateral_map::bilateral_map bilateral_map_warnings)
target_compile_options(result_abort PRIVATE -fno-exceptions -fno-rtti)
add_test(NAME result_read_on_error_aborts
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:result_abort>
          "-DMESSAGE=a Result was read while it holds an error (check it first): empty_mesh: the mesh is empty"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_abort.cmake)

# The header compiles alone under the strict flags, with and without exceptions.
foreach(flavour strict no_exceptions)
  add_library(header_alone_${flavour} OBJECT header_alone.cpp)
  target_link_libraries(header_alone_${flavour} PRIVATE bilateral_map::bilateral_map bilateral_map_warnings)
endforeach()
target_compile_options(header_alone_no_exceptions PRIVATE -fno-exceptions -fno-rtti)

# Consumers: through add_subdirectory, and through install + find_package. They take the
# build's compiler and none of its flags, so the build without exceptions (on g++, as the
# default build is) leaves them out: it would build the same consumers again.
if(NOT BILATERAL_MAP_NO_EXCEPTIONS)
  add_test(NAME consumer_add_subdirectory
    COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumers
            -DMODE=add_subdirectory -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
  add_test(NAME consumer_find_package
    COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumers
            -DMODE=find_package -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
  set_tests_properties(consumer_add_subdirectory consumer_find_package PROPERTIES COST 50)
endif()
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME header_assembled_from_parts COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/assemble.py --check)
endif()

# On real meshes, when the shared dataset sits beside the checkout (as on CI machines).
add_executable(reference_check reference_check.cpp)
target_link_libraries(reference_check PRIVATE bilateral_map_support bilateral_map_warnings)
# Features per mesh of the reference check (n(n-1) maps each): fewer under the sanitizers,
# which run it 4x slower.
set(BILATERAL_MAP_REFERENCE_FEATURES 12 CACHE STRING "Features per mesh in the TOSCA reference check")
set(_bm_tosca "${PROJECT_SOURCE_DIR}/../shared/data/tosca5k")
if(EXISTS "${_bm_tosca}/cat0.off")
  foreach(region path fuzzy)
    add_test(NAME tosca_reference_${region}
      COMMAND reference_check ${_bm_tosca}/cat0.off ${_bm_tosca}/david0.off ${_bm_tosca}/horse5.off --features ${BILATERAL_MAP_REFERENCE_FEATURES} --region ${region})
  endforeach()
  add_test(NAME tosca_reference_oriented
    COMMAND reference_check ${_bm_tosca}/cat0.off ${_bm_tosca}/david0.off ${_bm_tosca}/horse5.off --features ${BILATERAL_MAP_REFERENCE_FEATURES} --sides 2 --across 2)
  add_test(NAME tosca_reference_fuzzy_across
    COMMAND reference_check ${_bm_tosca}/cat0.off --features ${BILATERAL_MAP_REFERENCE_FEATURES} --region fuzzy --across 3)
  # match() against the step-by-step functions, and its confidence flag, on TOSCA pairs (in the
  # suite that builds the evaluation tools: once).
  if(BILATERAL_MAP_BUILD_EVALUATION)
    add_executable(tosca_match tosca_match.cpp)
    target_link_libraries(tosca_match PRIVATE bilateral_map_support bilateral_map_warnings)
    add_test(NAME tosca_match COMMAND tosca_match ${_bm_tosca})
    set_tests_properties(tosca_match PROPERTIES COST 90)
  endif()
  # A SCAPE pair once mapped half turned (its dataset beside the checkout too).
  set(_bm_scape "${PROJECT_SOURCE_DIR}/../shared/data/scape")
  if(BILATERAL_MAP_BUILD_EVALUATION AND EXISTS "${_bm_scape}/mesh014.off")
    add_executable(scape_match scape_match.cpp)
    target_link_libraries(scape_match PRIVATE bilateral_map_support bilateral_map_warnings)
    add_test(NAME scape_match COMMAND scape_match ${_bm_scape})
    set_tests_properties(scape_match PROPERTIES COST 80)
  endif()
  # A fresh build has no test timings, and ctest would start the tests in the order written,
  # this longest one (14 s in the gcc suite, 21 s under the sanitizers) among the last, with one
  # core idle meanwhile: a cost makes it start first. Likewise the consumers (5 s each).
  set_tests_properties(tosca_reference_oriented PROPERTIES COST 100)
endif()

# The tools: their command-line contract, the demo (pictures into the build tree), the plots
# of results/, and the root header against single_include/ (the same bytes of output).
if(BILATERAL_MAP_BUILD_TOOLS)
  add_test(NAME command_line_contract COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${PROJECT_BINARY_DIR}/tools)
  set_tests_properties(command_line_contract PROPERTIES COST 20)
  add_test(NAME tool_demo COMMAND bilateral_demo -o ${CMAKE_CURRENT_BINARY_DIR}/demo_out --features 20)
  set_tests_properties(tool_demo PROPERTIES PASS_REGULAR_EXPRESSION "pictures: .*map.svg")
  add_test(NAME tool_plot COMMAND bilateral_plot ${PROJECT_SOURCE_DIR}/results -o ${CMAKE_CURRENT_BINARY_DIR})
  # The GNU parallel recipe of docs/tools.md on watertight10 (with the evaluation tools: once,
  # in the gcc suite), when the dataset sits beside the checkout and parallel is installed.
  set(_bm_watertight "${PROJECT_SOURCE_DIR}/../shared/data/watertight10")
  find_program(BILATERAL_MAP_PARALLEL parallel)
  if(BILATERAL_MAP_BUILD_EVALUATION AND BILATERAL_MAP_PARALLEL AND EXISTS "${_bm_watertight}/001.off")
    add_test(NAME parallel_collection
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/parallel_collection.sh ${PROJECT_BINARY_DIR}/tools
              ${_bm_watertight} ${CMAKE_CURRENT_BINARY_DIR}/parallel_collection)
    set_tests_properties(parallel_collection PROPERTIES COST 60
                         PASS_REGULAR_EXPRESSION "the same [0-9]+ bytes as one process")
  endif()

  add_executable(root_header_descriptors root_header_descriptors.cpp)
  # The root header by its path (../bilateral_map.hpp), the procedural shape from support/.
  target_link_libraries(root_header_descriptors PRIVATE bilateral_map_support_headers bilateral_map_warnings)
  target_compile_features(root_header_descriptors PRIVATE cxx_std_17)
  add_test(NAME root_header_matches_single_include
    COMMAND ${CMAKE_COMMAND} -DA=$<TARGET_FILE:root_header_descriptors> -DB=$<TARGET_FILE:bilateral_descriptors>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_outputs.cmake)
endif()

# The examples run.
if(BILATERAL_MAP_BUILD_EXAMPLES)
  foreach(example dropin_glm dropin_array dropin_interleaved)
    add_test(NAME example_${example} COMMAND ${example})
  endforeach()
  add_test(NAME example_match_two_shapes COMMAND match_two_shapes)
  set_tests_properties(example_match_two_shapes PROPERTIES PASS_REGULAR_EXPRESSION "[0-9]+ matches; [0-9]+ of [0-9]+ vertices"
                       COST 20)
endif()

# The SI-HKS baseline of the tools, when Eigen and Spectra are found.
if(BILATERAL_MAP_HAVE_SPECTRA)
  add_executable(bilateral_map_tests_sihks test_sihks.cpp)
  target_link_libraries(bilateral_map_tests_sihks PRIVATE bilateral_map_support bilateral_map_warnings bilateral_map_sihks
                        doctest::doctest)
  doctest_discover_tests(bilateral_map_tests_sihks)
endif()
