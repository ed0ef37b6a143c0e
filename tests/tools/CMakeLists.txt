# Tests of tools/ (tests/CMakeLists.txt: rsc_test).
# --- tests ---
rsc_test(test_validator unit rsc::common rsc::model rsc::proximity rsc::cache rsc::preprocess rsc::plan rsc::motion rsc::planner rsc::validator)
rsc_test(test_view integration rsc::model rsc::render rsc::plan rsc::view)
rsc_test(test_preview_frames integration rsc::common rsc::model rsc::render rsc::cache rsc::preprocess)
rsc_test(test_bench integration rsc::model rsc::bench)
rsc_test(test_motion_bench unit rsc::common rsc::model rsc::surfaces rsc::motion_bench rsc::bench)
rsc_test(test_shapes unit rsc::common rsc::mesh rsc::surfaces rsc::shapes)
rsc_test(test_crowd unit rsc::common rsc::model rsc::proximity rsc::crowd yaml-cpp)
rsc_test(test_slurm_scripts unit rsc::bench)
rsc_test(test_slurm slurm rsc::common)
