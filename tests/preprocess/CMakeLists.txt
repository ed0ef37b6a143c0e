# Tests of preprocess/ (tests/CMakeLists.txt: rsc_test).
# --- tests ---
rsc_test(test_preprocess unit rsc::model rsc::proximity rsc::cache rsc::preprocess rsc::shapes)
