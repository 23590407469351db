include(GoogleTest)

# Unit tests: one executable per file, each test discovered by ctest.
file(GLOB UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp)
foreach(src ${UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE intrudermd_core GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()

# Validations: long statistical checks, `make validate` (ctest -L validation).
file(GLOB VALIDATION_TESTS CONFIGURE_DEPENDS validation/*.cpp)
foreach(src ${VALIDATION_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE intrudermd_core GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS validation)
endforeach()
