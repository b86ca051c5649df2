# Plugins (include/rayrobust/plugin.h): a C plugin with two kernels, the broken plugins
# rayrobust must refuse with one line and exit 2 (each the good one with one defect), and a
# bash script that loads them (plugin_test.sh).
function(rayrobust_test_plugin name)
  add_library(${name} MODULE moller_trumbore_plugin.c)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_compile_definitions(${name} PRIVATE ${ARGN})
  target_link_libraries(${name} PRIVATE m)
  set_target_properties(${name} PROPERTIES PREFIX "" C_STANDARD 99 C_VISIBILITY_PRESET hidden)
endfunction()
rayrobust_test_plugin(cmt_plugin)
rayrobust_test_plugin(bad_version_plugin RAYROBUST_TEST_VERSION=99)
rayrobust_test_plugin(bad_family_plugin RAYROBUST_TEST_FAMILY="torus")
rayrobust_test_plugin(bad_claim_plugin RAYROBUST_TEST_CLAIM="never_wrong")
rayrobust_test_plugin(bound_claim_plugin RAYROBUST_TEST_CLAIM="t_accuracy")
rayrobust_test_plugin(no_entry_plugin RAYROBUST_TEST_NO_ENTRY=1)
rayrobust_test_plugin(scene_plugin RAYROBUST_TEST_SCENE=1 RAYROBUST_TEST_NAME="scn")
rayrobust_test_plugin(half_scene_plugin RAYROBUST_TEST_HALF_SCENE=1)
rayrobust_test_plugin(crash_plugin RAYROBUST_TEST_CRASH=1 RAYROBUST_TEST_NAME="crash")
rayrobust_test_plugin(crash_scene_plugin RAYROBUST_TEST_SCENE=1 RAYROBUST_TEST_CRASH=1
                      RAYROBUST_TEST_NAME="crs")
rayrobust_test_plugin(hang_plugin RAYROBUST_TEST_HANG=1 RAYROBUST_TEST_NAME="hang")
rayrobust_test_plugin(sleep_plugin RAYROBUST_TEST_SLEEP=1 RAYROBUST_TEST_NAME="sleep")
rayrobust_test_plugin(slow_plugin RAYROBUST_TEST_SLOW=1 RAYROBUST_TEST_NAME="slow")
rayrobust_test_plugin(status_plugin RAYROBUST_TEST_STATUS=7 RAYROBUST_TEST_NAME="status")
rayrobust_test_plugin(unsupported_plugin RAYROBUST_TEST_STATUS=RAYROBUST_UNSUPPORTED
                      RAYROBUST_TEST_NAME="unsup")
add_test(NAME plugin COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plugin_test.sh $<TARGET_FILE:rayrobust>
                             $<TARGET_FILE_DIR:cmt_plugin> ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(plugin PROPERTIES TIMEOUT 600)
