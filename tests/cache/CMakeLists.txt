# Tests of cache/ (tests/CMakeLists.txt: rsc_test).
# --- tests ---
rsc_test(test_cache unit rsc::cache)
