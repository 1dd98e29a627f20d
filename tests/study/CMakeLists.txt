usph_add_gtest(test_study LABEL study SOURCES test_study.cpp)
add_dependencies(test_study usph fluid gravity elastic sand)
