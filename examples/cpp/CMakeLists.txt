# A program built against an installed balsim (docs/api.md):
#   cmake -S examples/cpp -B /tmp/apogee -DCMAKE_PREFIX_PATH=PREFIX && cmake --build /tmp/apogee
#   /tmp/apogee/apogee PREFIX/share/balsim/vehicles/robot9.yaml
cmake_minimum_required(VERSION 3.25)
project(balsim_apogee LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(balsim CONFIG REQUIRED)
add_executable(apogee apogee.cpp)
target_link_libraries(apogee PRIVATE balsim::balsim)
