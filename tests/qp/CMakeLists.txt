find_package(ALGLIB REQUIRED)
add_library(wos_test_alglib STATIC alglib_reference.cpp)
target_include_directories(wos_test_alglib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(wos_test_alglib SYSTEM PRIVATE ${ALGLIB_INCLUDE_DIRS})
target_link_libraries(wos_test_alglib PUBLIC wos::qp ${ALGLIB_LIB} PRIVATE wos_warnings)

wos_add_test(test_qp SOURCES test_qp.cpp DEPS wos::qp wos_test_alglib)
wos_add_test(test_qp_alloc SOURCES test_qp_alloc.cpp DEPS wos::qp wos_test_alloc)
