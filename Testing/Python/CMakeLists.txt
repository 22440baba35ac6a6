# Python pipeline tests: the wrapped `fatigueik` package from the build tree.
add_test(NAME python.pipeline
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_pipeline.py -v)
set_tests_properties(python.pipeline PROPERTIES LABELS "python"
  ENVIRONMENT "PYTHONPATH=${FATIGUEIK_PYTHONPATH};FATIGUEIK_DATA=${FATIGUEIK_DATA_DIR}")

# The runnable examples (Documentation/Examples/): a reach volume through vtkThreshold, a
# writer and an offscreen picture; a fatigue simulation played over its time steps.
add_test(NAME python.examples
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_examples.py -v)
set_tests_properties(python.examples PROPERTIES LABELS "python"
  ENVIRONMENT "PYTHONPATH=${FATIGUEIK_PYTHONPATH}:${CMAKE_CURRENT_SOURCE_DIR};FATIGUEIK_EXAMPLES=${CMAKE_SOURCE_DIR}/Documentation/Examples"
  ENVIRONMENT_MODIFICATION "FATIGUEIK_DATA=unset:")
