# libFuzzer targets (clang only): configure with
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DIMUALIGN_FUZZ=ON
# and run with scripts/fuzz.sh. Seeds are in fuzz/corpus/<target>/.
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src IN LISTS fuzz_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE imualign::imualign imualign_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  target_compile_definitions(${name} PRIVATE IMUALIGN_RUNTIME_HEADER="${PROJECT_SOURCE_DIR}/include/imualign/runtime/correct.hpp")
endforeach()
