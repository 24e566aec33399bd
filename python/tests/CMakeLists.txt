# pytest files of the Python package, registered with ctest (cmake/OfnHelpers.cmake ofn_pytest).
