# Tests of integration/ (tests/CMakeLists.txt: rsc_test).
# --- tests ---
rsc_test(test_cli integration rsc::common)
rsc_test(test_hostile_inputs integration rsc::common rsc::mesh rsc::model)
rsc_test(test_pipeline integration rsc::model rsc::cache rsc::pipeline rsc::planner)
rsc_test(test_real_scene slow rsc::mesh rsc::model rsc::cache rsc::preprocess rsc::plan rsc::planner rsc::validator rsc::shapes)
rsc_test(test_scenes3d slow rsc::model rsc::proximity rsc::cache rsc::preprocess rsc::plan rsc::motion rsc::planner rsc::validator)
rsc_test(test_fuzz_regressions unit rsc::common)
rsc_test(test_robot_scenes slow rsc::model rsc::proximity rsc::cache rsc::preprocess rsc::plan rsc::search rsc::planner rsc::validator)
rsc_test(test_sphere_cross_check integration rsc::mesh rsc::model rsc::proximity rsc::sphere_check rsc::motion_bench)
