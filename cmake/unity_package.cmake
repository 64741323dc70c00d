# The distributable Unity package (target unity_package, build/unity/), the pkg-config file,
# and their install rules. Included once from the top-level CMakeLists.
find_program(PATCHELF patchelf)
find_program(GNU_TAR tar)
set(DC_UNITY_DIR ${CMAKE_BINARY_DIR}/unity)
file(GLOB_RECURSE DC_UNITY_INPUTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bindings_csharp/DroneCine/*
     ${CMAKE_SOURCE_DIR}/bindings_csharp/package/*)
if(PATCHELF AND GNU_TAR)
  # Not part of ALL: assembling copies ~85 MB of libraries; ctest assembles it once (fixture).
  add_custom_command(OUTPUT ${DC_UNITY_DIR}/assembled.stamp
    COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}/bindings_csharp -DLIB=$<TARGET_FILE:dronecine>
            -DOUT=${DC_UNITY_DIR} -DPATCHELF=${PATCHELF} -DTAR=${GNU_TAR}
            -P ${CMAKE_SOURCE_DIR}/cmake/assemble_unity_package.cmake
    COMMAND ${CMAKE_COMMAND} -E touch ${DC_UNITY_DIR}/assembled.stamp
    DEPENDS dronecine ${DC_UNITY_INPUTS} ${CMAKE_SOURCE_DIR}/cmake/assemble_unity_package.cmake
    COMMENT "Assembling the Unity package")
  add_custom_target(unity_package DEPENDS ${DC_UNITY_DIR}/assembled.stamp)
  install(CODE "execute_process(COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target unity_package RESULT_VARIABLE rc)
    if(rc)
      message(FATAL_ERROR \"assembling the Unity package failed\")
    endif()")
  install(DIRECTORY ${DC_UNITY_DIR}/com.dronecine.dronecine DESTINATION ${CMAKE_INSTALL_DATADIR}/dronecine/unity USE_SOURCE_PERMISSIONS)
  install(DIRECTORY ${DC_UNITY_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dronecine/unity FILES_MATCHING PATTERN "*.tgz"
          PATTERN com.dronecine.dronecine EXCLUDE)
else()
  message(WARNING "patchelf or tar not found: no unity_package target (scripts/setup.sh installs patchelf)")
endif()

# The installed library finds what sits beside it, and its link-time directories.
set_target_properties(dronecine PROPERTIES INSTALL_RPATH "$ORIGIN" INSTALL_RPATH_USE_LINK_PATH TRUE)
install(FILES ${CMAKE_BINARY_DIR}/csharp/DroneCine.dll DESTINATION ${CMAKE_INSTALL_LIBDIR}/dronecine OPTIONAL)

file(RELATIVE_PATH DC_PC_TO_PREFIX ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" DC_PC_TO_PREFIX "${DC_PC_TO_PREFIX}")
configure_file(${CMAKE_SOURCE_DIR}/cmake/dronecine.pc.in ${CMAKE_BINARY_DIR}/dronecine.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/dronecine.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
