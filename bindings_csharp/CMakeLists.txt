# The C# wrapper (DroneCine.dll, compiled with Debian's mcs at C# 7.2, mono 6.8's newest, a subset of
# Unity's 7.3) and its
# smoke tests, run under mono by ctest against the freshly built libdronecine.so.
find_program(MCS mcs)
find_program(MONO mono)
if(NOT MCS OR NOT MONO)
  message(WARNING "mcs/mono not found: C# wrapper and smoke tests skipped (scripts/setup.sh installs them)")
  return()
endif()
file(GLOB DC_CS_RUNTIME CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/DroneCine/Runtime/*.cs)
file(GLOB DC_CS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cs)
# The sample's logic class runs in the smoke suite; its MonoBehaviour is compile-checked below.
set(DC_CS_SAMPLE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/package/Samples~/DroneCineDirector")
list(APPEND DC_CS_TESTS "${DC_CS_SAMPLE_DIR}/DirectorRig.cs")
set(DC_CS_DLL ${CMAKE_BINARY_DIR}/csharp/DroneCine.dll)
set(DC_CS_EXE ${CMAKE_BINARY_DIR}/csharp/DroneCineSmoke.exe)
add_custom_command(OUTPUT ${DC_CS_DLL}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/csharp
  COMMAND ${MCS} -nologo -langversion:7.2 -warnaserror+ -target:library -unsafe- -out:${DC_CS_DLL} ${DC_CS_RUNTIME}
  DEPENDS ${DC_CS_RUNTIME} COMMENT "mcs DroneCine.dll")
add_custom_command(OUTPUT ${DC_CS_EXE}
  COMMAND ${MCS} -nologo -langversion:7.2 -warnaserror+ -r:${DC_CS_DLL} -out:${DC_CS_EXE} ${DC_CS_TESTS}
  COMMAND ${CMAKE_COMMAND} -E copy ${DC_CS_DLL} ${CMAKE_BINARY_DIR}/csharp/
  DEPENDS ${DC_CS_TESTS} ${DC_CS_DLL} COMMENT "mcs DroneCineSmoke.exe")
# sizeof/offsetof of every struct in dronecine.h, generated from the header, for LayoutSmoke.
set(DC_LAYOUT_C ${CMAKE_BINARY_DIR}/csharp/layout_table.c)
set(DC_LAYOUT_TABLE ${CMAKE_BINARY_DIR}/csharp/layout_table.txt)
add_custom_command(OUTPUT ${DC_LAYOUT_C}
  COMMAND ${CMAKE_COMMAND} -DHEADER=${CMAKE_SOURCE_DIR}/plugin/include/dronecine/dronecine.h -DOUT=${DC_LAYOUT_C}
          -P ${CMAKE_SOURCE_DIR}/cmake/generate_layout_table.cmake
  DEPENDS ${CMAKE_SOURCE_DIR}/plugin/include/dronecine/dronecine.h ${CMAKE_SOURCE_DIR}/cmake/generate_layout_table.cmake
  COMMENT "Generating the header's struct layout table")
add_executable(dc_layout_table ${DC_LAYOUT_C})
target_include_directories(dc_layout_table PRIVATE ${CMAKE_SOURCE_DIR}/plugin/include)
add_custom_command(OUTPUT ${DC_LAYOUT_TABLE} COMMAND dc_layout_table > ${DC_LAYOUT_TABLE} DEPENDS dc_layout_table)
add_custom_target(csharp ALL DEPENDS ${DC_CS_EXE} ${DC_LAYOUT_TABLE} dronecine)
add_test(NAME csharp_smoke COMMAND ${MONO} --debug ${DC_CS_EXE} ${CMAKE_SOURCE_DIR}/samples)
set(DC_CS_ENV "LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/lib;MONO_ENV_OPTIONS=;DC_LAYOUT_TABLE=${DC_LAYOUT_TABLE}")
if(DC_SANITIZE)
  # mono is not instrumented: the sanitizer runtimes must come first, and mono's own SIGSEGV
  # handling (null checks) must stay mono's.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE _asan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE _ubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND DC_CS_ENV "LD_PRELOAD=${_asan}:${_ubsan}" "ASAN_OPTIONS=detect_leaks=0:handle_segv=0:allow_user_segv_handler=1")
endif()
set_tests_properties(csharp_smoke PROPERTIES ENVIRONMENT "${DC_CS_ENV}" WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/csharp)

# Compilation only: DroneCineDirector.cs against a stand-in of the UnityEngine types it uses.
set(DC_CS_SAMPLE_DLL ${CMAKE_BINARY_DIR}/csharp/DroneCineDirectorSample.dll)
add_custom_command(OUTPUT ${DC_CS_SAMPLE_DLL}
  COMMAND ${MCS} -nologo -langversion:7.2 -warnaserror+ -target:library -r:${DC_CS_DLL} -out:${DC_CS_SAMPLE_DLL}
          ${CMAKE_CURRENT_SOURCE_DIR}/tests/unity_standin/UnityEngine.cs "${DC_CS_SAMPLE_DIR}/DirectorRig.cs"
          "${DC_CS_SAMPLE_DIR}/DroneCineDirector.cs"
  DEPENDS ${DC_CS_DLL} ${CMAKE_CURRENT_SOURCE_DIR}/tests/unity_standin/UnityEngine.cs "${DC_CS_SAMPLE_DIR}/DroneCineDirector.cs"
          "${DC_CS_SAMPLE_DIR}/DirectorRig.cs"
  COMMENT "mcs DroneCineDirector sample (compile check against a UnityEngine stand-in)")
add_custom_target(csharp_sample_compiles ALL DEPENDS ${DC_CS_SAMPLE_DLL})

# The assembled Unity package (assembled once per ctest run, tests/CMakeLists.txt), run from its own folder.
if(TARGET unity_package AND NOT DC_SANITIZE)
  add_test(NAME csharp_package_smoke COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/package_test.sh
    ${CMAKE_BINARY_DIR}/unity/com.dronecine.dronecine ${CMAKE_SOURCE_DIR}/samples ${MCS} ${MONO}
    ${CMAKE_CURRENT_SOURCE_DIR}/tests ${CMAKE_BINARY_DIR}/csharp-package)
  set_tests_properties(csharp_package_smoke PROPERTIES FIXTURES_REQUIRED unity_pkg TIMEOUT 600
    ENVIRONMENT "DC_LAYOUT_TABLE=${DC_LAYOUT_TABLE}")
endif()
