# host/sim: quadrotor physics, scripted and mocap-driven targets, shared by the host and tests.
file(GLOB DC_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
if(DC_SIM_SOURCES)
  add_library(dronecine_sim STATIC ${DC_SIM_SOURCES})
  target_compile_options(dronecine_sim PRIVATE ${DC_WARNINGS})
  set(_vis PUBLIC)
else()
  add_library(dronecine_sim INTERFACE)
  set(_vis INTERFACE)
endif()
target_include_directories(dronecine_sim ${_vis} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dronecine_sim ${_vis} Eigen3::Eigen nlohmann_json::nlohmann_json dronecine dronecine_hardware)

# cairo draws every picture (text through fontconfig's DejaVu Sans, SVG and PNG output).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# fontconfig directly only to release its caches at exit (draw.cpp).
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
# The host uses only the public C header (plus sim and hardware, which are host-side).
# Everything but main.cpp is an object library, so tests/host can drive scenario runs the
# way the CLI does (object files keep the self-registering subcommands).
file(GLOB DC_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER DC_HOST_SOURCES EXCLUDE REGEX "/src/main\\.cpp$")
add_library(dronecine_hostlib OBJECT ${DC_HOST_SOURCES})
target_include_directories(dronecine_hostlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(dronecine_hostlib PRIVATE ${DC_WARNINGS})
target_link_libraries(dronecine_hostlib PUBLIC dronecine dronecine_sim dronecine_hardware nlohmann_json::nlohmann_json PkgConfig::CAIRO PkgConfig::FONTCONFIG Threads::Threads)
add_executable(dronecine-host ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
target_compile_options(dronecine-host PRIVATE ${DC_WARNINGS})
target_link_libraries(dronecine-host PRIVATE dronecine_hostlib)
set_target_properties(dronecine-host PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# Deterministic sample-scene generator (samples/gen); its output is committed in samples/scenes.
add_executable(dronecine-gen-scenes ${CMAKE_SOURCE_DIR}/samples/gen/generate_scenes.cpp)
target_compile_options(dronecine-gen-scenes PRIVATE ${DC_WARNINGS})
