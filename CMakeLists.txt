cmake_minimum_required(VERSION 3.22)
project(dronecine VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Symbols are hidden by default; only DC_API functions leave libdronecine.so.
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(DC_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(DC_TSAN "Build with ThreadSanitizer (the director's planning workers; docs/director.md)" OFF)
option(DC_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang; implies DC_SANITIZE)" OFF)
option(DC_BUILD_TESTS "Build the tests" ON)
option(DC_BUILD_BENCH "Build the benchmarks in tests/bench" ON)
option(DC_BUILD_CSHARP "Build the C# wrapper and its smoke tests (needs mcs and mono)" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# One set of flags for every Eigen user (ours and FCL's): no -march=native by default.
set(DC_WARNINGS -Wall -Wextra -Wpedantic)
if(DC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DC_FUZZ needs clang (CC=clang CXX=clang++): libFuzzer is part of clang")
  endif()
  set(DC_SANITIZE ON)
  # Coverage feedback in every library the harnesses reach; only fuzz_* link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=fuzzer-no-link)
endif()
if(DC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DC_TSAN)
  if(DC_SANITIZE)
    message(FATAL_ERROR "DC_TSAN and DC_SANITIZE cannot be combined (ThreadSanitizer excludes ASan)")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# ---- dronecine_core: every module of plugin/src except the C ABI ------------------------
file(GLOB_RECURSE DC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/plugin/src/*.cpp)
list(FILTER DC_CORE_SOURCES EXCLUDE REGEX "/plugin/src/api/")
add_library(dronecine_core STATIC ${DC_CORE_SOURCES})
target_include_directories(dronecine_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/plugin/src>
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/plugin/include>)
target_compile_options(dronecine_core PRIVATE ${DC_WARNINGS})
target_link_libraries(dronecine_core PUBLIC Eigen3::Eigen fcl embree assimp::assimp
  nlohmann_json::nlohmann_json PkgConfig::IPOPT Threads::Threads)

# ---- dronecine: the shared plugin behind dronecine.h ------------------------------------
file(GLOB DC_API_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/plugin/src/api/*.cpp)
add_library(dronecine SHARED ${DC_API_SOURCES})
target_compile_definitions(dronecine PRIVATE DC_BUILDING_LIBRARY)
target_compile_options(dronecine PRIVATE ${DC_WARNINGS})
target_include_directories(dronecine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/plugin/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(dronecine PRIVATE dronecine_core)
set_target_properties(dronecine PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
# Keep every symbol but the dc_ ones out of the dynamic table, whatever the static deps do.
# nodelete: hosts like mono dlclose the plugin at exit while Embree's TBB workers still run in it.
target_link_options(dronecine PRIVATE -Wl,--exclude-libs,ALL -Wl,-z,nodelete)

# ---- hardware links, simulator, host -----------------------------------------------------
file(GLOB DC_HW_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/hardware/src/*.cpp)
if(DC_HW_SOURCES)
  add_library(dronecine_hardware STATIC ${DC_HW_SOURCES})
  target_compile_options(dronecine_hardware PRIVATE ${DC_WARNINGS})
  set(_hwvis PUBLIC)
else()
  add_library(dronecine_hardware INTERFACE)
  set(_hwvis INTERFACE)
endif()
target_include_directories(dronecine_hardware ${_hwvis} ${CMAKE_SOURCE_DIR}/hardware/include)
target_link_libraries(dronecine_hardware ${_hwvis} Eigen3::Eigen Threads::Threads)

add_subdirectory(host)

# ---- install + package config ------------------------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS dronecine EXPORT dronecineTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY plugin/include/dronecine DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS dronecine-host RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT dronecineTargets NAMESPACE dronecine:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dronecine)
configure_package_config_file(cmake/dronecineConfig.cmake.in
  ${CMAKE_BINARY_DIR}/dronecineConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dronecine)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/dronecineConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/dronecineConfig.cmake ${CMAKE_BINARY_DIR}/dronecineConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dronecine)
install(DIRECTORY samples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dronecine/samples PATTERN gen EXCLUDE)
include(cmake/unity_package.cmake)

if(DC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(DC_BUILD_CSHARP)
    add_subdirectory(bindings_csharp)
  endif()
endif()
