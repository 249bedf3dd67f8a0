# A project outside imualign that uses an installed imualign through find_package, as a
# user's project would (issue 11 item 5). Built and run by the CTest test install.consumer.
cmake_minimum_required(VERSION 3.25)
project(imualign_install_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(imualign REQUIRED)
if(NOT imualign_VERSION VERSION_EQUAL IMUALIGN_EXPECTED_VERSION)
  message(FATAL_ERROR "find_package(imualign) found version ${imualign_VERSION}, expected ${IMUALIGN_EXPECTED_VERSION}")
endif()
find_package(imualign ${IMUALIGN_EXPECTED_VERSION} EXACT REQUIRED)  # the ConfigVersion file answers

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE imualign::imualign)
target_compile_definitions(consumer PRIVATE IMUALIGN_EXPECTED_VERSION="${IMUALIGN_EXPECTED_VERSION}")
