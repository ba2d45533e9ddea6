find_package(GTest REQUIRED)
# NB: after the build type's flags on the command line, so it wins (CHARGENAV_TEST_OPTIMIZE).
# The test files whose bodies are brute-force references (hot loops over every cell) are
# compiled at -O1 whatever the level: at -O0 under the sanitizers they took a minute.
if(CHARGENAV_TEST_OPTIMIZE)
  add_compile_options(${CHARGENAV_TEST_OPTIMIZE})
  set_source_files_properties(grid/test_fields.cpp grid/test_clearance.cpp PROPERTIES COMPILE_OPTIONS -O1)
endif()
include(GoogleTest)

# The third-party benchmark data: CHARGENAV_SHARED_DATA (top-level CMakeLists.txt;
# default data/third_party). Tests that need it fail with a clear message when it is missing.

# One test executable per module: tests/<module>/*.cpp -> test_<module>.
function(chargenav_module_tests name)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${name} ${srcs})
  target_link_libraries(test_${name} PRIVATE chargenav::${ARGV1} chargenav::internal GTest::gtest GTest::gtest_main Threads::Threads)
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${name} PRIVATE
    CHARGENAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CHARGENAV_SHARED_DATA="${CHARGENAV_SHARED_DATA}"
    CHARGENAV_CLI="$<TARGET_FILE:chargenav_cli>")
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

chargenav_module_tests(core core)
chargenav_module_tests(grid grid)
chargenav_module_tests(search search)
if(TARGET test_search)
  # test_real_maps.cpp smooths and measures the real-map paths; test_plan_pipeline.cpp and
  # test_planner_registry.cpp run the plan pipeline.
  target_link_libraries(test_search PRIVATE chargenav::smooth chargenav::metrics chargenav::pipeline)
endif()
chargenav_module_tests(metrics metrics)
chargenav_module_tests(smooth smooth)
if(TARGET test_smooth)
  # The smoother's property tests smooth the paths of every planner (search).
  target_link_libraries(test_smooth PRIVATE chargenav::search)
endif()
chargenav_module_tests(robot robot)
chargenav_module_tests(local local)
chargenav_module_tests(perception perception)
chargenav_module_tests(fusion fusion)
if(TARGET test_fusion)
  # test_global_planner.cpp loads a shipped scenario (sim) to check the controller's derived setup.
  target_link_libraries(test_fusion PRIVATE chargenav::sim)
endif()
chargenav_module_tests(sim sim)
chargenav_module_tests(bridge bridge)
if(TARGET test_bridge)
  # test_navigator.cpp drives a Navigator in the simulator's world (sim) and loads shipped maps.
  target_link_libraries(test_bridge PRIVATE chargenav::sim)
endif()
chargenav_module_tests(render render)
chargenav_module_tests(experiments experiments)
if(TARGET test_experiments)
  # test_sweep_cli.cpp runs `chargenav sweep`.
  add_dependencies(test_experiments chargenav_cli)
endif()
# The report cannot drift (docs/reproduction.md): one `reproduce --quick` run into a
# temporary folder (fixture), checked by test_reproduce_report against the committed
# docs/results/report.md.
if(TARGET test_experiments)
  set(reproduce_quick_dir ${CMAKE_BINARY_DIR}/reproduce_quick_tmp)
  add_test(NAME reproduce_quick_run
           COMMAND $<TARGET_FILE:chargenav_cli> reproduce --quick --data data --out ${reproduce_quick_dir}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(reproduce_quick_run PROPERTIES FIXTURES_SETUP reproduce_quick LABELS experiments)
  add_test(NAME reproduce_quick_cleanup COMMAND ${CMAKE_COMMAND} -E rm -rf ${reproduce_quick_dir})
  set_tests_properties(reproduce_quick_cleanup PROPERTIES FIXTURES_CLEANUP reproduce_quick LABELS experiments)
  add_executable(test_reproduce_report ${CMAKE_CURRENT_SOURCE_DIR}/experiments/reproduce/test_reproduce_report.cpp)
  target_link_libraries(test_reproduce_report PRIVATE chargenav::experiments GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_reproduce_report PRIVATE CHARGENAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             CHARGENAV_REPRODUCE_QUICK_DIR="${reproduce_quick_dir}")
  add_dependencies(test_reproduce_report chargenav_cli)
  gtest_discover_tests(test_reproduce_report DISCOVERY_TIMEOUT 60
                       PROPERTIES FIXTURES_REQUIRED reproduce_quick LABELS experiments)
endif()

# `chargenav sweep --slurm` against a real single-node Slurm cluster that the script
# starts and stops itself (munged, slurmctld, slurmd in a temporary folder, free
# localhost ports; docs/cluster.md). It fails, not skips, without Slurm (scripts/setup.sh
# installs slurm-wlm and munge). About 40 s, mostly Slurm's scheduling and sbatch
# --wait's polling; not in the sanitizer run (scripts/sanitize.sh).
add_test(NAME slurm.single_node
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh $<TARGET_FILE:chargenav_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm.single_node PROPERTIES LABELS slurm TIMEOUT 240 RESOURCE_LOCK chargenav_slurm_cluster)

chargenav_module_tests(cli chargenav)
if(TARGET test_cli)
  add_dependencies(test_cli chargenav_cli)
  # test_option_agreement.cpp parses the declared flags in-process (apps/chargenav/cli_options.cpp).
  target_link_libraries(test_cli PRIVATE chargenav_cli_shared)
endif()

# Size limits of the library's sources (DEVELOPERS guide; issue 24): no function over
# 80 lines and no file over 600 lines in the folders listed (tests/style/size_limits.py
# names each breach as file:line). More folders go on the command line.
if(Python3_EXECUTABLE)
  set(CHARGENAV_PYTHON3 ${Python3_EXECUTABLE})
else()
  find_program(CHARGENAV_PYTHON3 NAMES python3 HINTS /usr/bin)
endif()
if(CHARGENAV_PYTHON3)
  add_test(NAME style.size_limits
           COMMAND ${CHARGENAV_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/style/size_limits.py
                   ${PROJECT_SOURCE_DIR}/src/search ${PROJECT_SOURCE_DIR}/src/pipeline
                   ${PROJECT_SOURCE_DIR}/src/local ${PROJECT_SOURCE_DIR}/src/fusion)
  add_test(NAME style.size_limits_self_test
           COMMAND ${CHARGENAV_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/style/size_limits.py --self-test)
  set_tests_properties(style.size_limits style.size_limits_self_test PROPERTIES LABELS style)
endif()

# The third-party data the tests read (CHARGENAV_SHARED_DATA, default data/third_party)
# is the published bytes: every file of data/third_party/SHA256SUMS is there, unchanged
# (a git end-of-line conversion or a stale copy would show here; data/third_party/README.md).
add_test(NAME third_party.checksums
         COMMAND sha256sum --quiet --strict -c ${PROJECT_SOURCE_DIR}/data/third_party/SHA256SUMS
         WORKING_DIRECTORY ${CHARGENAV_SHARED_DATA})
set_tests_properties(third_party.checksums PROPERTIES LABELS data)

# The examples (examples/), built outside the source tree against a copy installed
# into a temporary prefix, found through find_package(chargenav), and run: five
# steps (install, configure, build, run, clean) chained by CTest fixtures
# (docs/embedding.md). Labels `examples` and `slow` (about 35 s with a warm ccache,
# 90 s cold, on 2 busy cores: mostly the configure and the compile). Not in
# sanitizer builds (the installed static libraries would need the sanitizer runtime
# in the examples' link too; the code they run is covered by the suite there).
if(CHARGENAV_INSTALL AND NOT CHARGENAV_SANITIZE)
  find_program(CHARGENAV_CCACHE ccache)
  set(ex_args
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DPREFIX=${PROJECT_BINARY_DIR}/examples-prefix
    -DEXAMPLES_SRC=${PROJECT_SOURCE_DIR}/examples
    -DEXAMPLES_BIN=${PROJECT_BINARY_DIR}/examples-build
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DSHARED_DATA=${CHARGENAV_SHARED_DATA}
    -DPARALLEL=2)
  if(CHARGENAV_CCACHE)
    list(APPEND ex_args -DLAUNCHER=${CHARGENAV_CCACHE})
  endif()
  set(ex_script ${PROJECT_SOURCE_DIR}/cmake/examples_test.cmake)
  foreach(step install configure build run clean)
    add_test(NAME examples.${step} COMMAND ${CMAKE_COMMAND} -DSTEP=${step} ${ex_args} -P ${ex_script})
    set_tests_properties(examples.${step} PROPERTIES LABELS "examples;slow" RESOURCE_LOCK chargenav_examples)
  endforeach()
  set_tests_properties(examples.install PROPERTIES FIXTURES_SETUP chargenav_installed)
  set_tests_properties(examples.configure PROPERTIES FIXTURES_REQUIRED chargenav_installed
                                                     FIXTURES_SETUP chargenav_examples_configured)
  set_tests_properties(examples.build PROPERTIES
    FIXTURES_REQUIRED "chargenav_installed;chargenav_examples_configured" FIXTURES_SETUP chargenav_examples_built)
  set_tests_properties(examples.run PROPERTIES
    FIXTURES_REQUIRED "chargenav_installed;chargenav_examples_configured;chargenav_examples_built")
  set_tests_properties(examples.clean PROPERTIES
    FIXTURES_CLEANUP "chargenav_installed;chargenav_examples_configured;chargenav_examples_built")
  # The CLI built against the same installed copy (apps/ as a project of its own, which
  # reaches the installed headers only) and run beside the in-tree CLI
  # (tests/package/cli_installed_test.sh). Labels `install`, `package`, `slow`: about
  # 60 s cold on 2 cores (CLI11 is most of the compile), a few seconds with a warm ccache.
  set(cli_launcher "")
  if(CHARGENAV_CCACHE)
    set(cli_launcher ${CHARGENAV_CCACHE})
  endif()
  add_test(NAME install.cli
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/package/cli_installed_test.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/examples-prefix ${PROJECT_BINARY_DIR}/install-cli-test ${CMAKE_GENERATOR}
                   ${CMAKE_CXX_COMPILER} $<TARGET_FILE:chargenav_cli> "${cli_launcher}")
  set_tests_properties(install.cli PROPERTIES LABELS "install;package;slow" TIMEOUT 600
                       FIXTURES_REQUIRED chargenav_installed)
endif()

# The ROS 1 nodes against a real roscore (docs/ros.md; CTest label ros1): each script
# starts `roscore -p PORT` on a free port of 127.0.0.1 with a private ROS_HOME and
# ROS_LOG_DIR under build/ros1_tests, both nodes through ros1/launch/chargenav.launch on
# simulated time (a rate factor above 1), a rospy/actionlib client, and kills every
# process at the end. Alone (RUN_SERIAL): the nodes run at a rate factor of real time,
# and beside another test on CI's two cores paper_moving's episode failed once in a
# full ctest -j2 (the node's cycles fell behind simulated time); alone it passed every time.
# Debian's rospy is for /usr/bin/python3 (not a pyenv or venv interpreter).
if(TARGET chargenav_ros1_node)
  find_program(CHARGENAV_ROS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  set(ros1_dir ${CMAKE_CURRENT_SOURCE_DIR}/ros1)
  set(ros1_args ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  add_test(NAME ros1.episode_paper_moving
           COMMAND ${CHARGENAV_ROS_PYTHON3} ${ros1_dir}/test_episode.py ${ros1_args}
                   data/scenarios/paper_moving.yaml ros1/params/paper_moving.yaml 3 $<TARGET_FILE:chargenav_cli>)
  add_test(NAME ros1.episode_tb3_sandbox
           COMMAND ${CHARGENAV_ROS_PYTHON3} ${ros1_dir}/test_episode.py ${ros1_args}
                   data/scenarios/ros/tb3_sandbox.yaml ros1/params/tb3_sandbox.yaml 3 $<TARGET_FILE:chargenav_cli>
                   data/third_party/ros/tb3_sandbox.yaml)  # the node's ~map: it publishes /map itself
  foreach(t preempt_cancel abort missing_transform map_change)
    add_test(NAME ros1.${t} COMMAND ${CHARGENAV_ROS_PYTHON3} ${ros1_dir}/test_${t}.py ${ros1_args})
  endforeach()
  set_tests_properties(ros1.episode_paper_moving ros1.episode_tb3_sandbox ros1.preempt_cancel ros1.abort
                       ros1.missing_transform ros1.map_change
                       PROPERTIES LABELS ros1 TIMEOUT 180 RUN_SERIAL TRUE)
endif()
