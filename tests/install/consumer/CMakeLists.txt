cmake_minimum_required(VERSION 3.22)
project(dronecine_consumer C)
find_package(dronecine REQUIRED)
add_executable(minimal ${MINIMAL_C})
# minimal.c calls sqrt: libm is the program's own dependency, not the library's to pass on.
target_link_libraries(minimal PRIVATE dronecine::dronecine m)
