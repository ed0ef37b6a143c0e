# Tests of planner/ (tests/CMakeLists.txt: rsc_test).
# --- tests ---
rsc_test(test_ik unit rsc::common rsc::model rsc::motion)
rsc_test(test_ik_puma integration rsc::common rsc::model rsc::motion)
rsc_test(test_motion_planner unit rsc::motion)
rsc_test(test_search unit rsc::model rsc::cache rsc::preprocess rsc::search rsc::validator)
rsc_test(test_rsc integration rsc::common rsc::model rsc::cache rsc::preprocess rsc::plan rsc::planner rsc::validator rsc::crowd)
rsc_test(test_swept_volume unit rsc::common rsc::mesh rsc::model rsc::surfaces rsc::cache rsc::preprocess rsc::motion)
rsc_test(test_blocking_graph unit rsc::common rsc::search)
rsc_test(test_options unit rsc::common rsc::plan rsc::planner rsc::validator CLI11::CLI11)
rsc_test(test_panda_grasp integration rsc::mesh rsc::model rsc::cache rsc::preprocess rsc::plan rsc::planner rsc::validator rsc::view rsc::shapes)
rsc_test(test_planner_registry unit rsc::common rsc::model rsc::proximity rsc::cache rsc::preprocess rsc::search rsc::planner rsc::validator rsc::example_planner)
