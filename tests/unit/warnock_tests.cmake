ct_test(test_warnock test_warnock.cpp)
