# A tiny project consuming an installed Mix-ME: find_package(mixme) + mixme::mixme.
cmake_minimum_required(VERSION 3.25)
project(mixme_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(mixme 0.1 REQUIRED)
add_executable(mixme_consumer main.cc)
target_link_libraries(mixme_consumer PRIVATE mixme::mixme)
target_compile_definitions(mixme_consumer PRIVATE MIXME_MODELS_DIR="${mixme_MODELS_DIR}")
