find_package(GTest REQUIRED)
# One GoogleTest executable per folder of tests/ (one suite per module). Core-module suites
# link the static core; suites under api/ link only the shared plugin, as an engine would.
set(DC_SAMPLES_DIR ${CMAKE_SOURCE_DIR}/samples)
file(GLOB DC_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${DC_TEST_DIRS})
  get_filename_component(name ${dir} NAME)
  if(NOT IS_DIRECTORY ${dir} OR name STREQUAL "bench" OR name STREQUAL "install" OR name STREQUAL "support"
     OR name STREQUAL "fuzz")
    continue()
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT srcs)
    continue()
  endif()
  add_executable(test_${name} ${srcs})
  target_compile_options(test_${name} PRIVATE ${DC_WARNINGS})
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(test_${name} PRIVATE DC_SAMPLES_DIR="${DC_SAMPLES_DIR}"
    DC_BINARY_DIR="${CMAKE_BINARY_DIR}")
  if(name STREQUAL "api")
    target_link_libraries(test_${name} PRIVATE dronecine GTest::gtest GTest::gtest_main)
  elseif(name STREQUAL "host" OR name STREQUAL "interop")
    target_link_libraries(test_${name} PRIVATE dronecine_hostlib GTest::gtest GTest::gtest_main)
  elseif(name STREQUAL "sim" OR name STREQUAL "hardware")
    target_link_libraries(test_${name} PRIVATE dronecine dronecine_sim dronecine_hardware dronecine_core GTest::gtest GTest::gtest_main)
  else()
    target_link_libraries(test_${name} PRIVATE dronecine_core GTest::gtest GTest::gtest_main)
  endif()
  add_test(NAME ${name} COMMAND test_${name} --gtest_brief=1)
  set_tests_properties(${name} PROPERTIES WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()

# The director's C ABI suites (DirectorApi, DirectorAsync, RoadmapOffThread) run as their own entry, labelled
# async, so a ThreadSanitizer build can select them: ctest -L async (docs/director.md).
if(TARGET test_api)
  set(DC_DIRECTOR_SUITES "*DirectorApi*:DirectorAsync*:RoadmapOffThread*")
  set_tests_properties(api PROPERTIES ENVIRONMENT "GTEST_FILTER=-${DC_DIRECTOR_SUITES}")
  add_test(NAME api_director COMMAND test_api --gtest_brief=1 --gtest_filter=${DC_DIRECTOR_SUITES})
  set_tests_properties(api_director PROPERTIES WORKING_DIRECTORY ${CMAKE_BINARY_DIR} LABELS async TIMEOUT 600)
endif()

# The host's bad-input table on its own, for the sanitizer suite (scripts/fuzz.sh): the whole
# host suite runs whole scenarios and takes ten minutes sanitized; the plain build runs it all.
if(TARGET test_host AND DC_SANITIZE)
  add_test(NAME host_bad_input COMMAND test_host --gtest_brief=1 --gtest_filter=*HostBadInput*)
  set_tests_properties(host_bad_input PROPERTIES WORKING_DIRECTORY ${CMAKE_BINARY_DIR} TIMEOUT 600)
endif()

# The interop suite's client, node-ar-drone, from the npm registry into the build folder.
# Without node or the registry it is left out and the suite skips with the reason.
if(TARGET test_interop)
  target_compile_definitions(test_interop PRIVATE DC_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_test(NAME interop_npm_install
    COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_BINARY_DIR}/interop -P ${CMAKE_CURRENT_SOURCE_DIR}/interop/install_ar_drone.cmake)
  set_tests_properties(interop_npm_install PROPERTIES FIXTURES_SETUP ar_drone_npm TIMEOUT 300)
  set_tests_properties(interop PROPERTIES FIXTURES_REQUIRED ar_drone_npm TIMEOUT 300
    SKIP_REGULAR_EXPRESSION "DC_INTEROP_SKIPPED")
endif()

if(DC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(fuzz)

# The install test: install into a scratch prefix, then build samples/minimal.c against it
# with find_package(dronecine), and run it.
add_test(NAME install_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DSANITIZE=${DC_SANITIZE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(install_package PROPERTIES TIMEOUT 600)
# The Unity package is assembled once (a fixture) for the install test and the C# package test.
if(TARGET unity_package)
  add_test(NAME unity_package_assemble COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target unity_package)
  set_tests_properties(unity_package_assemble PROPERTIES FIXTURES_SETUP unity_pkg TIMEOUT 600)
  set_tests_properties(install_package PROPERTIES FIXTURES_REQUIRED unity_pkg)
endif()

# The committed sample scenes are exactly what samples/gen produces.
add_test(NAME samples_up_to_date
  COMMAND ${CMAKE_COMMAND} -DGEN=$<TARGET_FILE:dronecine-gen-scenes> -DSAMPLES=${CMAKE_SOURCE_DIR}/samples/scenes
          -DWORK=${CMAKE_BINARY_DIR}/samples-check -P ${CMAKE_CURRENT_SOURCE_DIR}/install/samples_check.cmake)

# Randomized safety episodes (docs/safety.md): a small fixed-seed set; the 1000-episode run is
# the documented command `dronecine-host stress --episodes 1000 --seed 1`.
add_test(NAME stress_small
  COMMAND dronecine-host stress --episodes 30 --seed 1 --duration 8 --samples ${DC_SAMPLES_DIR}
          -o ${CMAKE_BINARY_DIR}/stress_small.json)
set_tests_properties(stress_small PROPERTIES TIMEOUT 600)
# Avoidable contact episodes that no longer have one (docs/safety.md), replayed one by one: each
# fails on exit status 3 (a drone inside its radius with an escape it did not take). A few
# seconds each. Seed 1 84 to seed 2 451: 2026-12-15's, fixed by the lagged-attitude model;
# 1:348 to 3:422: contacts on 0c7c7f4, none once the filter owns the yaw while it binds; 3:47: a
# contact with that alone, none with the standoff from moving actors. 3:76 failed (exit status 1)
# while dc_step refused two coincident framed targets; it holds the framing now. 1:351: a box
# pinning a drone against a wall, none once the filter takes the way over the top. 4:343, 3:1,
# 4:118: framing drones dodging props towards running actors, none once dodge points are
# kept clear of the actors too. 6:491 to 5:327 (unseen seeds, 2026-12-25): a vertical command
# flipping every step at the least relaxation (6:491), drones caught between two ways out
# (6:417, between two actors) and filtered commands predicted inside the margin, none with the
# held escapes.
foreach(case IN ITEMS 1:84 1:211 1:268 1:389 1:477 2:9 2:127 2:140 2:196 2:200 2:451 1:348 1:468 3:235 3:409 3:422 3:47 3:76 1:351 4:343 3:1 4:118
                      6:491 6:417 6:450 6:268 6:337 6:392 6:67 5:318 5:320 5:325 5:327)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 seed)
  list(GET parts 1 episode)
  add_test(NAME stress_regression_s${seed}_e${episode}
    COMMAND dronecine-host stress --seed ${seed} --episode ${episode} --duration 8 --samples ${DC_SAMPLES_DIR}
            -o ${CMAKE_BINARY_DIR}/stress_regression_s${seed}_e${episode}.json)
  set_tests_properties(stress_regression_s${seed}_e${episode} PROPERTIES TIMEOUT 120)
endforeach()
