# A project outside FatigueIK that uses an installed FatigueIK through find_package, as a user
# would: Testing/Install/CMakeLists.txt configures, builds and runs it against a fresh install.
cmake_minimum_required(VERSION 3.16)
project(FatigueIKDownstream LANGUAGES C CXX)

find_package(FatigueIK 0.1 REQUIRED COMPONENTS Core Filters)

add_executable(downstream main.cxx)
target_compile_features(downstream PRIVATE cxx_std_17)
target_link_libraries(downstream PRIVATE FatigueIK::Core FatigueIK::Filters)
target_compile_definitions(downstream PRIVATE
  "DOWNSTREAM_DATA_DIR=\"${FatigueIK_DATA_DIR}\"")
