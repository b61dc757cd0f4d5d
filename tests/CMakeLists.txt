find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(troupe-scripted-robot support/scripted_robot.cpp)
target_include_directories(troupe-scripted-robot PRIVATE support)
target_link_libraries(troupe-scripted-robot PRIVATE troupe::client CLI11::CLI11)

# A sender of refused robot commands, for the scenario tests that flood a trial.
add_executable(troupe-test-flood support/flood_sender.cpp)
target_link_libraries(troupe-test-flood PRIVATE troupe::client CLI11::CLI11)

add_executable(troupe_unit_tests
  unit/test_geometry.cpp
  unit/test_metric.cpp
  unit/test_laser.cpp
  unit/test_blobfinder.cpp
  unit/test_ranger.cpp
  unit/test_bumper.cpp
  unit/test_obstacle_rangers.cpp
  unit/test_fiducial.cpp
  unit/test_fiducial_io.cpp
  unit/test_gripper.cpp
  unit/test_world_loader.cpp
  unit/test_floor_plan.cpp
  unit/test_stage_world.cpp
  unit/test_robot_models.cpp
  unit/test_determinism.cpp
  unit/test_worker_pool.cpp
  unit/test_box2d_timers.cpp
  unit/test_duration_histogram.cpp
  unit/test_lcm_codec.cpp
  unit/test_networks.cpp
  unit/test_controller.cpp
  unit/test_algorithms.cpp
  unit/test_params.cpp
  unit/test_runner.cpp
  unit/test_eta_estimator.cpp
  unit/test_trial.cpp
  unit/test_trial_feed.cpp
  unit/test_obstacle.cpp
  unit/test_obstacles_objects.cpp
  unit/test_obstacle_sections.cpp
  unit/test_world_events.cpp
  unit/test_lanes.cpp
  unit/test_retransmit_timer.cpp
  unit/test_message_auth.cpp
  unit/test_main_guard.cpp)
target_include_directories(troupe_unit_tests PRIVATE support)
target_link_libraries(troupe_unit_tests PRIVATE troupe::inprocess troupe::runner GTest::gtest_main PkgConfig::PNG z box2d::box2d)
target_compile_definitions(troupe_unit_tests PRIVATE TROUPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET troupe_viewer)
  target_sources(troupe_unit_tests PRIVATE unit/test_viewer_scene.cpp unit/test_viewer_guard.cpp
                 unit/test_viewer_page_messages.cpp unit/test_viewer_log_index.cpp unit/test_compact_log.cpp
                 unit/test_resim_recording.cpp
                 unit/test_trial_picture.cpp)
  target_link_libraries(troupe_unit_tests PRIVATE troupe_viewer troupe::trial_picture)
endif()
gtest_discover_tests(troupe_unit_tests DISCOVERY_TIMEOUT 30)

# Scenario tests start real troupe-server and robot processes over real LCM.
# Each test runs in a network namespace of its own (tools/in_netns.sh),
# so that no packet leaves it and ctest -j cannot mix trials; where namespaces
# are not allowed the script runs it on the host with ttl=0 and its own port.
add_executable(troupe_scenario_tests
  scenario/test_server_scenarios.cpp
  scenario/test_robot_scenarios.cpp
  scenario/test_runner_scenarios.cpp
  scenario/test_lane_scenarios.cpp
  scenario/test_loss_scenarios.cpp
  scenario/test_protocol_scenarios.cpp
  scenario/test_program_tops.cpp
  scenario/test_flood_scenarios.cpp
  scenario/test_input_scenarios.cpp
  scenario/test_ranger_bumper_scenarios.cpp
  scenario/test_fiducial_scenarios.cpp
  scenario/test_floor_plan_scenarios.cpp
  scenario/test_obstacle_scenarios.cpp
  scenario/test_stage_scenarios.cpp
  scenario/test_recording_scenarios.cpp)
target_include_directories(troupe_scenario_tests PRIVATE support)
target_link_libraries(troupe_scenario_tests PRIVATE troupe::inprocess nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(troupe_scenario_tests PRIVATE
  TROUPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TROUPE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(troupe_scenario_tests troupe-server troupe-scripted-robot troupe-test-flood troupe-robot troupe-run troupe-import-stage)
# The optional programs' tops are tested where they are built.
if(TARGET troupe-view)
  add_dependencies(troupe_scenario_tests troupe-view)
  target_compile_definitions(troupe_scenario_tests PRIVATE TROUPE_HAVE_VIEW)
endif()
if(TROUPE_BUILD_BENCHMARKS)  # tools/bench is added after this folder
  add_dependencies(troupe_scenario_tests troupe-bench-core troupe-bench-controllers troupe-bench-soak)
  target_compile_definitions(troupe_scenario_tests PRIVATE TROUPE_HAVE_BENCH)
endif()
set_target_properties(troupe_scenario_tests PROPERTIES
  CROSSCOMPILING_EMULATOR ${PROJECT_SOURCE_DIR}/tools/in_netns.sh)
gtest_discover_tests(troupe_scenario_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS scenario)

# Robots on another "host": two network namespaces joined by a veth pair (needs root, as CI has).
add_test(NAME Scenario.RobotsOnAnotherHostThroughALauncherGiveTheSameTrial
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scenario/two_hosts.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(Scenario.RobotsOnAnotherHostThroughALauncherGiveTheSameTrial PROPERTIES TIMEOUT 180 LABELS scenario)

# On a real Slurm cluster (slurm-wlm and munge, which tools/troupe installs): a throwaway cluster
# of this machine per case, its nodes network namespaces (needs root, as CI has).
function(troupe_slurm_case name case)
  add_test(NAME Slurm.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scenario/slurm.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(Slurm.${name} PROPERTIES TIMEOUT 600 LABELS "scenario;slurm")
endfunction()
troupe_slurm_case(AJobArrayOfShardsMergesIntoTheOneMachineTable shards)
troupe_slurm_case(TheTunerOnAnAllocationKilledAndResumedEndsAsALocalStudy tune)
troupe_slurm_case(RobotsOfOneTrialOnTwoNodesThroughSrunGiveTheSameTrial launcher)

if(TROUPE_BUILD_JAVA AND TARGET troupe_lcm_jar)
  add_test(NAME lcm_spy_finds_every_troupe_type
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scenario/spy_finds_types.sh ${PROJECT_SOURCE_DIR}/tools/troupe ${CMAKE_BINARY_DIR})
  set_tests_properties(lcm_spy_finds_every_troupe_type PROPERTIES TIMEOUT 90 LABELS scenario)
  add_test(NAME JavaDecoders.RefuseAGarbledCountOrLengthBeforeAllocating
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/java/garbled_decoders.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(JavaDecoders.RefuseAGarbledCountOrLengthBeforeAllocating PROPERTIES TIMEOUT 60 LABELS unit)
endif()

# The viewer, as a person would check it: a real trial, troupe-view, and a
# headless Chromium over its DevTools protocol (tests/viewer). One ctest per
# case, each in a network namespace of its own.
if(TARGET troupe-view)
  # Each case of a script in tests/viewer, as Viewer.<class>.<test>.
  function(troupe_viewer_cases script)
    foreach(case ${ARGN})
      add_test(NAME Viewer.${case}
               COMMAND ${PROJECT_SOURCE_DIR}/tools/in_netns.sh /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/${script}
                       ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${case})
      set_tests_properties(Viewer.${case} PROPERTIES TIMEOUT 180 LABELS "scenario;viewer")
    endforeach()
  endfunction()
  troupe_viewer_cases(test_viewer.py
      Live.test_the_page_follows_a_lock_step_trial_and_pause_stops_the_server
      Live.test_clicking_a_robot_shows_its_readings_conditions_and_network_row
      Live.test_on_the_monitor_url_the_page_watches_pauses_and_inspects_without_joining_the_trial
      Recorded.test_a_recorded_log_ends_in_the_state_results_json_records_and_drives_a_live_viewer
      Recorded.test_an_in_process_recording_is_the_same_trial
      Recorded.test_a_resimulation_recording_replays_in_the_page_and_exports_as_its_lcm_log
      Recorded.test_replay_seek_shows_the_recorded_frame_of_that_step
      Recorded.test_render_writes_a_clip_ffprobe_confirms_and_a_still_of_a_known_world_state)
  # Its HTTP port under attack and misuse.
  troupe_viewer_cases(test_viewer_guard.py
      Origin.test_a_page_of_another_origin_cannot_pause_or_end_a_trial_and_the_viewers_own_page_can
      Limits.test_pages_past_the_limit_are_refused_and_the_page_is_still_served
      Limits.test_an_oversized_message_closes_only_its_page_and_memory_stays_bounded
      Limits.test_slow_requests_do_not_stop_the_page_being_served
      Messages.test_malformed_live_messages_are_answered_counted_and_the_viewer_lives
      Messages.test_malformed_replay_messages_are_answered_and_a_good_seek_still_works
      Files.test_replay_and_render_refuse_a_device_a_fifo_and_a_file_of_zeros_at_once)
endif()

# The Python SDK (client/python), in the venv tools/troupe makes: its example forager and
# troupe-robot processes in real trials. One ctest per case, each in a network namespace of its own.
set(TROUPE_PYTHON ${PROJECT_SOURCE_DIR}/.venv/bin/python CACHE FILEPATH "Python of the venv with the SDK installed (tools/troupe makes it)")
foreach(case
    Env1.test_one_python_robot_and_three_troupe_robots_complete_an_env1_trial_with_a_secret
    Example.test_the_example_forager_alone_brings_both_pucks_home
    Example.test_in_real_time_the_python_robot_drives_at_the_servers_pace
    Restart.test_the_python_robot_killed_and_restarted_attaches_again
    Leave.test_a_robot_on_a_data_lane_that_detaches_from_its_step_function_leaves_cleanly
    Supervise.test_a_supervisor_with_the_secret_pauses_steps_and_ends_the_trial_and_one_without_is_ignored
    Attach.test_an_unsigned_request_with_the_robots_nonce_sent_first_does_not_turn_it_away
    Attach.test_a_robot_detached_at_its_deadline_attaches_again_with_a_fresh_nonce
    Attach.test_a_robot_with_a_secret_takes_no_unsigned_reply_and_says_the_server_has_no_secret
    MixedTeam.test_a_python_controller_drives_a_small_robot_of_the_mixed_team_by_its_infrared_ring_and_bumper
    Api)
  add_test(NAME PythonSdk.${case}
           COMMAND ${PROJECT_SOURCE_DIR}/tools/in_netns.sh ${TROUPE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_sdk.py
                   ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(PythonSdk.${case} PROPERTIES TIMEOUT 300 LABELS "scenario;python")
endforeach()

# troupe.engine and troupe.envs: the in-process bindings (build/python/troupe_engine) with the venv's SDK,
# numpy, PettingZoo and Gymnasium. The case that compares with a trial over LCM runs in a network namespace.
if(TARGET troupe_engine)
  foreach(case
      SameTrial.test_each_study_arena_and_algorithm_ends_as_troupe_run_in_process_ends_it
      SameTrial.test_an_experiments_reading_and_layout_are_the_trial_troupe_run_gives
      SameTrial.test_world_events_of_an_events_file_act_in_process_as_troupe_run_acts_on_them
      SameTrial.test_a_python_robot_in_process_ends_the_trial_as_the_same_robot_over_lcm
      SameTrial.test_a_team_driven_by_arrays_ends_as_the_same_commands_given_one_by_one
      Arrays Hooks Transports Threads BadInput)
    add_test(NAME PythonEngine.${case}
             COMMAND ${PROJECT_SOURCE_DIR}/tools/in_netns.sh ${TROUPE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_engine.py
                     ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${case})
    set_tests_properties(PythonEngine.${case} PROPERTIES TIMEOUT 600 LABELS "python;engine"
                         ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  endforeach()
  foreach(case PettingZoo Rewards Determinism Gymnasium BadActions)
    add_test(NAME PythonEnvs.${case}
             COMMAND ${TROUPE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_envs.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${case})
    set_tests_properties(PythonEnvs.${case} PROPERTIES TIMEOUT 600 LABELS "python;engine"
                         ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  endforeach()
  # The CMA-ES example (docs/LEARNING.md) in a short mode: end to end, its JSON, the same run for the same seed.
  foreach(case Example Batch BadInput)
    add_test(NAME PythonLearning.${case}
             COMMAND ${TROUPE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_learning.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${case})
    set_tests_properties(PythonLearning.${case} PROPERTIES TIMEOUT 600 LABELS "python;engine"
                         ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  endforeach()
endif()

# troupe-tune (tools/tune): real in-process trials through troupe-run score workers, with the
# system Python's python3-cmaes. A study stopped with kill -9 and run again ends as an unbroken one.
foreach(case
    test_a_study_killed_and_run_again_ends_exactly_as_an_unbroken_one
    test_the_best_parameters_are_a_file_that_reruns_the_tuned_trials_in_troupe_run
    test_a_candidate_the_worker_refuses_scores_zero_and_the_search_goes_on
    test_bad_input_is_refused_with_a_message_naming_it
    test_a_horizon_objective_and_a_low_quantile)
  add_test(NAME Tune.${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_tune.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(Tune.${case} PROPERTIES TIMEOUT 300 LABELS "scenario;tune")
endforeach()

# The Python tools (readings_report, the tuner, protocol_report) take the algorithms and
# their keys from troupe-run keys, on tiny cases.
foreach(case
    test_troupe_run_keys_lists_the_algorithms_with_their_keys
    test_readings_report_takes_the_names_and_titles_from_keys
    test_readings_report_refuses_an_algorithm_keys_does_not_know
    test_the_tuner_takes_the_algorithm_and_its_keys_from_keys)
  add_test(NAME ToolsKeys.${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_tools_keys.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ToolsKeys.${case})
  set_tests_properties(ToolsKeys.${case} PROPERTIES TIMEOUT 300 LABELS "tools")
endforeach()

# The message fuzzers' seeds are written for the message types as they are (tests/fuzz/make_message_seeds.py).
add_test(NAME FuzzSeeds.AreWrittenForTheMessageTypesAsBuilt
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/check_message_seeds.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})

# Stage world files (docs/STAGE.md) through the programs a user runs: troupe-import-stage
# writes a world troupe loads (it checks that itself), refuses one it cannot represent naming
# file, line and word; troupe-run runs a .world over real LCM (troupe-server converting it).
set(TROUPE_STAGE_WORLDS ${PROJECT_SOURCE_DIR}/tests/worlds/stage)
add_test(NAME StageImport.WritesAWorldTroupeLoads
         COMMAND troupe-import-stage ${TROUPE_STAGE_WORLDS}/arena.world --out ${CMAKE_CURRENT_BINARY_DIR}/stage-arena.yaml)
add_test(NAME StageImport.RefusesAnOmniDriveNamingFileLineAndWord
         COMMAND troupe-import-stage ${TROUPE_STAGE_WORLDS}/errors/omni.world --out ${CMAKE_CURRENT_BINARY_DIR}/stage-omni.yaml)
set_tests_properties(StageImport.RefusesAnOmniDriveNamingFileLineAndWord PROPERTIES
                     PASS_REGULAR_EXPRESSION "omni.world:3: 'omni': troupe's robots have a differential drive")
add_test(NAME StageImport.TroupeRunRunsAStageWorldOverLcm
         COMMAND ${PROJECT_SOURCE_DIR}/tools/in_netns.sh $<TARGET_FILE:troupe-run> trial ${TROUPE_STAGE_WORLDS}/short.world
                 --algorithm standard --seed 2 --lcm-url "udpm://239.255.76.67:7741?ttl=0"
                 --out ${CMAKE_CURRENT_BINARY_DIR}/stage-arena-trial)
set_tests_properties(StageImport.TroupeRunRunsAStageWorldOverLcm PROPERTIES TIMEOUT 120 LABELS scenario
                     PASS_REGULAR_EXPRESSION "trial done: .*stage-arena-trial/results.json")
add_test(NAME StageImport.AWorldWithoutAHomeSaysHowToGiveOne
         COMMAND troupe-import-stage ${TROUPE_STAGE_WORLDS}/no_home.world --out ${CMAKE_CURRENT_BINARY_DIR}/stage-no-home.yaml)
set_tests_properties(StageImport.AWorldWithoutAHomeSaysHowToGiveOne PROPERTIES
                     PASS_REGULAR_EXPRESSION "no_home.world: no home: .*--home X_MIN,X_MAX,Y_MIN,Y_MAX")
add_test(NAME StageImport.HomeGivenOnTheCommandLine
         COMMAND troupe-import-stage ${TROUPE_STAGE_WORLDS}/no_home.world --home 0,1,0,6 --out ${CMAKE_CURRENT_BINARY_DIR}/stage-home.yaml)
