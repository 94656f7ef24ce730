include(Catch)
foreach(folder core road_profiles driveline drivers plant can estimators scenarios montecarlo apps)
  add_subdirectory(${folder})
endforeach()
if(WB_FUZZ)
  add_subdirectory(fuzz)
endif()

# An estimator from outside the project, built against the installed library (not under the
# sanitizers: the example is an ordinary build of its own).
if(NOT WB_SANITIZE AND NOT WB_FUZZ)
  add_test(NAME custom_estimator_builds_against_the_installed_library
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/examples/build_custom_estimator.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/custom_estimator)
  set_tests_properties(custom_estimator_builds_against_the_installed_library PROPERTIES
                       PASS_REGULAR_EXPRESSION "flat_road_mass +final mass error [-+][0-9.]+ %.*rls_mff +final mass error")
endif()
