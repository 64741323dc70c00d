# Installs the built project into a scratch prefix and builds samples/minimal.c against the
# installed package config, then runs it on the default scene and checks what it printed.
set(prefix ${BUILD_DIR}/install-test/prefix)
set(work ${BUILD_DIR}/install-test/build)
file(REMOVE_RECURSE ${BUILD_DIR}/install-test)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix}
  RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
# A sanitized library needs a sanitized program around it (the runtime must load first).
set(consumer_flags)
if(SANITIZE)
  set(consumer_flags -DCMAKE_C_FLAGS=-fsanitize=address,undefined -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined)
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${work} ${consumer_flags}
  -DCMAKE_PREFIX_PATH=${prefix} -DMINIMAL_C=${SOURCE_DIR}/samples/minimal.c
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "configuring against the installed package failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${work} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "building samples/minimal.c against the installed package failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${work}/minimal ${prefix}/share/dronecine/samples/scenes/studio.obj
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(rc)
  message(FATAL_ERROR "minimal failed (${rc}):\n${out}\n${err}")
endif()
# The walk must have happened, not just exited 0: a roadmap, goals along the way, arrival.
foreach(expected "roadmap: [1-9][0-9]* spheres" "t= 0.00 s  goal" "DC_ERROR_IO" "the drone reached its viewpoint")
  if(NOT out MATCHES "${expected}")
    message(FATAL_ERROR "minimal's output lacks \"${expected}\":\n${out}")
  endif()
endforeach()
