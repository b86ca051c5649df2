# The mesh level's structures (src/rayrobust/accel/) against the brute force of the same
# triangle kernel and against the exact mesh oracle (oracle/mesh_oracle.hpp), and the OFF
# loader's checks on tests/data/meshes/.
rayrobust_add_test(bvh_test SOURCES bvh_test.cpp LIBS rayrobust_verify)
rayrobust_add_test(grid_test SOURCES grid_test.cpp LIBS rayrobust_verify)
target_compile_definitions(bvh_test PRIVATE RAYROBUST_TEST_MESHES="${PROJECT_SOURCE_DIR}/tests/data/meshes")
rayrobust_add_test(kd_tree_test SOURCES kd_tree_test.cpp LIBS rayrobust_verify)
rayrobust_add_test(octree_test SOURCES octree_test.cpp LIBS rayrobust_verify)
rayrobust_add_test(bsp_tree_test SOURCES bsp_tree_test.cpp LIBS rayrobust_verify)
rayrobust_add_test(grid_of_bvhs_test SOURCES grid_of_bvhs_test.cpp LIBS rayrobust_verify)
