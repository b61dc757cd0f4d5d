# libFuzzer harnesses (clang: configure with the "fuzz" preset). Each decode
# path of the server, the robot and the viewer (and what a page and an HTTP
# request bring the viewer), and each loader (world, floor-plan images, Stage world,
# events, parameters, experiment), under AddressSanitizer and UBSan. Seed
# corpora in corpus/<harness>/; tools/troupe fuzz runs each for a bounded time.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TROUPE_BUILD_FUZZERS needs clang (cmake --preset fuzz)")
endif()
set(TROUPE_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
function(troupe_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${TROUPE_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${TROUPE_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()
troupe_fuzzer(fuzz_server_messages troupe::server_io)
troupe_fuzzer(fuzz_robot_messages troupe::control)
troupe_fuzzer(fuzz_viewer_messages troupe::viewer)
troupe_fuzzer(fuzz_viewer_page_messages troupe::viewer)
troupe_fuzzer(fuzz_viewer_http troupe::viewer)
troupe_fuzzer(fuzz_compact_log troupe::viewer)
troupe_fuzzer(fuzz_world_file troupe::server_io)
troupe_fuzzer(fuzz_floor_plan_image troupe::server_io)
troupe_fuzzer(fuzz_stage_world troupe::server_io)
troupe_fuzzer(fuzz_events troupe::server_io)
troupe_fuzzer(fuzz_params_file troupe::control)
troupe_fuzzer(fuzz_experiment_file troupe::runner)
target_compile_definitions(fuzz_experiment_file PRIVATE TROUPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
