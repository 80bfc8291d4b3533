# Checks that keep the repository as CONTRIBUTING.md describes it (ctest label "unit": they take
# well under a second). Each checker has a --self-test: a tree with known violations that it
# must report (the positive control).
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# core/ includes only the standard library, Eigen and its own lower layers.
add_test(NAME check_core_includes
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/core_includes.py
                 ${PROJECT_SOURCE_DIR}/core)
add_test(NAME check_core_includes_self_test
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/core_includes.py --self-test)
# Every IDL type has an explicit extensibility, and it is @final (docs/TOPICS.md).
add_test(NAME check_idl_extensibility
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/idl_extensibility.py
                 ${PROJECT_SOURCE_DIR}/idl)
add_test(NAME check_idl_extensibility_self_test
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/idl_extensibility.py
                 --self-test)
# Every section of docs/MODEL.md that a comment cites exists.
add_test(NAME check_model_sections
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/model_sections.py
                 ${PROJECT_SOURCE_DIR})
add_test(NAME check_model_sections_self_test
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/model_sections.py --self-test)
set_tests_properties(check_core_includes check_core_includes_self_test check_idl_extensibility
                     check_idl_extensibility_self_test check_model_sections
                     check_model_sections_self_test PROPERTIES LABELS unit TIMEOUT 60)
