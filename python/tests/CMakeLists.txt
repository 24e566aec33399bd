# The Python package's pytest files, one ctest each (cmake/OfnHelpers.cmake ofn_pytest).
ofn_pytest(python.run ${CMAKE_CURRENT_SOURCE_DIR}/test_run.py)
ofn_pytest(python.errors ${CMAKE_CURRENT_SOURCE_DIR}/test_errors.py)
ofn_pytest(python.stepping ${CMAKE_CURRENT_SOURCE_DIR}/test_stepping.py)
ofn_pytest(python.plugin ${CMAKE_CURRENT_SOURCE_DIR}/test_plugin.py LABELS plugin)
ofn_pytest(python.threads ${CMAKE_CURRENT_SOURCE_DIR}/test_threads.py LABELS slow)
ofn_pytest(python.gym ${CMAKE_CURRENT_SOURCE_DIR}/test_gym.py)
ofn_pytest(python.sweep ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep.py LABELS sweep)
ofn_pytest(python.install ${CMAKE_CURRENT_SOURCE_DIR}/test_install.py LABELS install)
